<?xml version="1.0" encoding="UTF-8"?>
<!--
  REMUS 100 (Prestero 2001), the same vehicle as remus100.xml with the four fins in
  LIFT/DRAG form (seed eqs. 25-32 in vector form, docs/model.md) instead of Prestero's
  coefficient form. Every number is a row of tests/unit/data/remus100_prestero.csv with the
  same name.

  Differences from remus100.xml and why:
  - no Yuudr/Zuuds/Muuds/Nuudr terms: the fin elements below produce the control force;
  - no fin parts of the motion terms (Yurf Zuqf Muwf Nuvf Muqf Nurf): a lift/drag fin sees
    its local inflow v + omega x r, so its lift due to v, w, q, r comes out of the fin
    model; keeping those terms too would count the fin lift twice;
  - the body-lift terms keep their own names: Yuvl, Zuwl (-28.6, which is also the value
    Prestero prints for the combined Yuv/Zuw), Muwl, Nuvl.
  Magnitude: each fin gives rho/2 CL_alpha S_fin u^2 delta = 10.7 u^2 delta N, so a pair
  gives 21.4 u^2 delta, 2.2 times Prestero's printed Yuudr = 9.64 (the scale
  inconsistency docs/model.md records). The signs agree with the coefficient form.
  Fin drag: the CSV gives no profile or induced drag of the fins, so dragZero/dragInduced
  are omitted (= 0), like Prestero's coefficient form, which has no fin drag term.
  Stall: the CSV gives no stall angle (NACA 0012 stalls near 15 deg, but no row of the
  data says so), so there is no stall limit; the actuator limit 13.6 deg keeps the
  geometric angle below that anyway.
-->
<coefficientSet vehicle="REMUS100_liftdrag" version="1">
  <source>T. Prestero, Verification of a Six-Degree of Freedom Simulation Model for the REMUS Autonomous Underwater Vehicle, MS thesis, MIT/WHOI Joint Program, Sept. 2001 (Appendix B/C adjusted values); transcribed in remus100_prestero.csv, cross-checked against gtri/scrimmage UUV6DOF and the DSTO/Sgarioto coefficient file.</source>
  <conventions>
    <origin>Centre of buoyancy (CB), 0.611 m aft of the nose tip (thesis Sec. 3.1, Table 2.4/A.3). The nose tip is at x = +0.610 m, the tail end at x = -0.721 m.</origin>
    <axes>SNAME body axes: x forward, y starboard, z down; NED inertial frame. Inertias about the CB; products of inertia zero.</axes>
    <finSign channel="delta_r">Positive rudder (both rudder fins together) lifts toward +y at the tail (Yuudr &gt; 0, Nuudr &lt; 0): negative yaw moment, the vehicle turns to PORT (Prestero Figs. 4-1/4-2, eq. 4.43; Fig. 8-2). Fossen's MSS remus100.m uses the opposite rudder sign.</finSign>
    <finSign channel="delta_s">Positive stern plane (both stern-plane fins together) gives -Z (upward force) at the tail (Zuuds &lt; 0, Muuds &lt; 0): nose down, the vehicle DIVES (Prestero Sec. 7.5.2).</finSign>
  </conventions>
  <!-- shared by the four fins through ref="" -->
  <constants>
    <constant name="S_fin" value="0.00665" unit="m^2" source="Prestero 2001 Table 2.2 / Table A.5 (p.102) planform area" note="Same in MSS remus100.m (S_fin=0.00665) and Sgarioto."/>
    <constant name="CL_alpha" value="3.12" unit="1/rad" source="Prestero 2001 Table 2.2 / A.5 fin lift slope, eq.4.38 [1/(2 a pi)+1/(pi ARe)]^-1"/>
    <constant name="x_finpost" value="-0.638" unit="m" source="Prestero 2001 Table 2.2 / A.5 moment arm wrt CB" note="Nuudr/Yuudr=-6.15/9.64=-0.638 (consistent)."/>
    <constant name="a_fin_roll_mean" value="0.1172" unit="m" source="Prestero 2001 Sec.4.3.3 (fin height above centerline averaged to 0.1172 m for eq.4.21)" note="Ariza (GitHub ArizaWilmerUTAS/Semiempirical-coefficients-for-underwater-vehicles) uses a_fin=0.131 'corrected from Prestero'."/>
  </constants>
  <rigidBody>
    <!-- m is derived as W/g (the CSV row m = 30.48 is itself W/g rounded) -->
    <weight name="W" value="299.0" unit="N" source="Prestero 2001 Table 2.3 and Table A.1 (p.101) 'Measured Vehicle Weight'" note="Cross-check: scrimmage mass 30.4791 kg = 299/9.81; Sgarioto m=30.48 kg."/>
    <gravity name="g" value="9.81" unit="m/s^2" source="assumed (not printed in thesis)" note="Used only to get m from W. Some ports use 9.8 (m=30.51 kg)."/>
    <xG name="xg" value="0.0" unit="m" source="Prestero 2001 Table 2.5 / Table A.4 (p.102) CG wrt origin at CB"/>
    <yG name="yg" value="0.0" unit="m" source="Prestero 2001 Table 2.5 / Table A.4"/>
    <zG name="zg" value="0.0196" unit="m" source="Prestero 2001 Table 2.5 / Table A.4 (+1.96e-002); also Table 8.1 initial condition" note="CG below CB. Same in scrimmage UUV6DOF.xml and all ports checked."/>
    <Ixx name="Ixx" value="0.177" unit="kg*m^2" source="Prestero 2001 Table 2.6 Moments of Inertia wrt Origin at CB" note="Estimated from vehicle weight list (Sec.2.6)."/>
    <Iyy name="Iyy" value="3.45" unit="kg*m^2" source="Prestero 2001 Table 2.6"/>
    <Izz name="Izz" value="3.45" unit="kg*m^2" source="Prestero 2001 Table 2.6"/>
    <Ixy name="Ixy" value="0.0" unit="kg*m^2" source="Prestero 2001 Sec.2.6" note="Products of inertia assumed zero (two planes of symmetry)."/>
    <Ixz name="Ixz" value="0.0" unit="kg*m^2" source="Prestero 2001 Sec.2.6"/>
    <Iyz name="Iyz" value="0.0" unit="kg*m^2" source="Prestero 2001 Sec.2.6"/>
  </rigidBody>
  <hydrostatics>
    <!-- Vol = B/(rho g) is derived; B = 306 N is the transcription's choice (docs/model.md; B_tableA1 = 308 N not used) -->
    <buoyancy name="B" value="306.0" unit="N" source="Prestero 2001 Table 2.3 'Vehicle Weight and Buoyancy' +3.06e+002" note="DISAGREEMENT: Table A.1 (p.101) prints 'Measured Vehicle Buoyancy' +3.08e+002 N. 306 chosen (chapter-2 table; ~1.5 lbf positive buoyancy per Sec.2.4/7.4.2; used by scrimmage). See B_tableA1."/>
    <xB name="xb" value="0.0" unit="m" source="Prestero 2001 Sec.3.1 (origin at CB)"/>
    <yB name="yb" value="0.0" unit="m" source="Prestero 2001 Sec.3.1"/>
    <zB name="zb" value="0.0" unit="m" source="Prestero 2001 Sec.3.1"/>
    <!-- a one-row density profile: constant density -->
    <density name="rho" value="1030.0" unit="kg/m^3" source="Prestero 2001 Table 2.7 / Table A.1 (p.101) 'Seawater Density' +1.03e+003"/>
  </hydrostatics>
  <!-- M_A[i][j] = M_A[j][i] = -value. The model computes the added-mass Coriolis forces
       F_I2 from this matrix (Kirchhoff), which reproduces Prestero's added-mass cross terms
       Xwq Xqq Xvr Xrr Ywp Ypq Zvp Zrp Mvp Mrp Nwp Npq and the *a parts of the composite
       coefficients (Yura = Xudot, Zuqa = -Xudot, Muwa = -(Zwdot - Xudot), Muqa = -Zqdot,
       Nuva = -(Xudot - Yvdot), Nura = Yrdot). Those are therefore NOT in <terms>.
       (Kirchhoff with the adjusted Kpdot gives Mrp = Kpdot - Nrdot = 4.81; the printed 4.86
       was computed with the unadjusted Kpdot.) -->
  <addedMass coriolis="kirchhoff">
    <entry name="Xudot" value="-0.93" unit="kg" row="X" col="u" source="Prestero 2001 Table B.1 / C.5 (p.106) (-9.30e-001)" note="Blevins ellipsoid, alpha=0.0359 (Table A.1). All ports agree."/>
    <entry name="Yvdot" value="-35.5" unit="kg" row="Y" col="v" source="Prestero 2001 Table B.1 / C.5" note="strip theory eq.4.20"/>
    <entry name="Yrdot" value="1.93" unit="kg*m/rad" row="Y" col="r" source="Prestero 2001 Table B.1 / C.5"/>
    <entry name="Zwdot" value="-35.5" unit="kg" row="Z" col="w" source="Prestero 2001 Table B.1 / C.5"/>
    <entry name="Zqdot" value="-1.93" unit="kg*m/rad" row="Z" col="q" source="Prestero 2001 Table B.1 / C.5"/>
    <entry name="Kpdot" value="-0.0704" unit="kg*m^2/rad" row="K" col="p" source="Prestero 2001 Table B.2 / C.5 (-7.04e-002), adjusted x5 (Table 8.2)" note="Unadjusted -1.41e-2 (Table 4.3; scrimmage -0.0141). Mean fin height for eq.4.21: 0.1172 m."/>
    <entry name="Mwdot" value="-1.93" unit="kg*m" row="M" col="w" source="Prestero 2001 Table B.2 / C.5"/>
    <entry name="Mqdot" value="-4.88" unit="kg*m^2/rad" row="M" col="q" source="Prestero 2001 Table B.2 / C.5"/>
    <entry name="Nvdot" value="1.93" unit="kg*m" row="N" col="v" source="Prestero 2001 Table B.2 / C.5"/>
    <entry name="Nrdot" value="-4.88" unit="kg*m^2/rad" row="N" col="r" source="Prestero 2001 Table B.2 / C.5"/>
  </addedMass>
  <terms>
    <!-- quadratic drag (Prestero eq. 4.49): these ARE the cross-flow integral of his Ch. 4 -->
    <term name="Yvv" value="-1310.0" unit="kg/m" dof="Y" family="damping" factors="v |v|" source="Prestero 2001 Table B.1 (p.103) / C.2 (p.105), adjusted x10 (Table 8.2)" note="Y=Yvv*v*|v|. Unadjusted Table 4.2 value -131 (see Yvv_unadjusted). scrimmage uses -131; Sgarioto/DSTO -1310."/>
    <term name="Yrr" value="0.632" unit="kg*m/rad^2" dof="Y" family="damping" factors="r |r|" source="Prestero 2001 Table B.1 / C.2 (Yrrd)" note="Y=Yrr*r*|r|. Not adjusted."/>
    <term name="Zww" value="-131.0" unit="kg/m" dof="Z" family="damping" factors="w |w|" source="Prestero 2001 Table B.1 / C.2 as printed (-1.31e+002)" note="Z=Zww*w*|w|. DISAGREEMENT: Table 8.2 lists a x10 factor for Zww, which would give -1310 (Sgarioto/DSTO uses -1310), but B.1/C.2 print -131. Kept as printed; see Zww_adjusted_x10."/>
    <term name="Zqq" value="-0.632" unit="kg*m/rad^2" dof="Z" family="damping" factors="q |q|" source="Prestero 2001 Table B.1 / C.2 (Zqqd)" note="Z=Zqq*q*|q|"/>
    <term name="Kpp" value="-0.13" unit="kg*m^2/rad^2" dof="K" family="damping" factors="p |p|" source="Prestero 2001 Table B.2 / C.3 (-1.30e-001), adjusted x100 (Table 8.2)" note="K=Kpp*p*|p|. Unadjusted -1.30e-3 (Table 4.3; scrimmage -0.0013)."/>
    <term name="Mww" value="3.18" unit="kg" dof="M" family="damping" factors="w |w|" source="Prestero 2001 Table B.2 (p.104) / C.2 (Mwwd)" note="M=Mww*w*|w|"/>
    <term name="Mqq" value="-188.0" unit="kg*m^2/rad^2" dof="M" family="damping" factors="q |q|" source="Prestero 2001 Table B.2 / C.2 (-1.88e+002), adjusted" note="M=Mqq*q*|q|. DISAGREEMENT: unadjusted Table 4.3 value -9.40; Table 8.2 prints factor 12.5 (would give -117.5) but B.2/C.2 print -188 (=x20). scrimmage uses -9.40; Sgarioto -188."/>
    <term name="Nvv" value="-3.18" unit="kg" dof="N" family="damping" factors="v |v|" source="Prestero 2001 Table B.2 / C.2 (Nvvd)" note="N=Nvv*v*|v|"/>
    <term name="Nrr" value="-94.0" unit="kg*m^2/rad^2" dof="N" family="damping" factors="r |r|" source="Prestero 2001 Table B.2 / C.2 (-9.40e+001), adjusted x10 (Table 8.2)" note="Unadjusted -9.40 (Table 4.3; scrimmage uses -9.40)."/>
    <!-- body lift only; the fins' lift due to motion comes from the fin elements -->
    <term name="Yuvl" value="-28.6" unit="kg/m" dof="Y" family="damping" factors="u v" source="Prestero 2001 Table C.4 (p.106) body lift"/>
    <term name="Zuwl" value="-28.6" unit="kg/m" dof="Z" family="damping" factors="u w" source="Prestero 2001 Table C.4"/>
    <term name="Muwl" value="-4.47" unit="kg" dof="M" family="damping" factors="u w" source="Prestero 2001 Table C.4 (Muwb)"/>
    <term name="Nuvl" value="4.47" unit="kg" dof="N" family="damping" factors="u v" source="Prestero 2001 Table C.4 (Nuvb)"/>
  </terms>
  <!-- Cross-flow drag integral (seed eq. 16, docs/model.md) over the Myring hull, DISABLED by default:
       Prestero's Yvv, Zww, Mww, Nvv, Yrr, Zqq, Mqq, Nrr above already are this integral
       (his eqs. 4.9-4.12 with cdc = 1.1, then adjusted), so enabling both would count the
       cross-flow drag twice. Enable it only together with removing those terms.
       The hull: Myring parameters of Table 2.1, nose tip at x_b2 = +0.61 m (Table A.2). -->
  <crossflow kind="myring" law="single" enabled="false" gaussPoints="16">
    <cd name="cdc_cylinder_crossflow" value="1.1" unit="1" source="Prestero 2001 Table A.1 / Sec.4.2.2 (Hoerner)"/>
    <noseLength name="myring_a" value="0.191" unit="m" source="Prestero 2001 Table 2.1 Myring Parameters (nose length)" note="Myring origin at nose; r(x) nose eq.2.1, tail eq.2.2."/>
    <noseOffset name="myring_a_offset" value="0.0165" unit="m" source="Prestero 2001 Table 2.1 (nose offset, missing nose length)"/>
    <midLength name="myring_b" value="0.654" unit="m" source="Prestero 2001 Table 2.1 (midbody length)"/>
    <tailLength name="myring_c" value="0.541" unit="m" source="Prestero 2001 Table 2.1 (tail length)"/>
    <tailOffset name="myring_c_offset" value="0.0368" unit="m" source="Prestero 2001 Table 2.1 (tail offset, missing tail length)"/>
    <noseExponent name="myring_n" value="2.0" unit="1" source="Prestero 2001 Table 2.1 (exponential coefficient)" note="Note Myring code uses n=1.25; Prestero's dimensional table prints n=2."/>
    <tailAngle name="myring_theta" value="0.436" unit="rad" source="Prestero 2001 Table 2.1 'Included Tail Angle' +4.36e-001" note="Text calls the included angle 2*theta; the tail equation 2.2 uses tan(theta). Ambiguous in source."/>
    <diameter name="myring_d" value="0.191" unit="m" source="Prestero 2001 Table 2.1 (maximum hull diameter)"/>
    <noseX name="x_b2" value="0.61" unit="m" source="Prestero 2001 Table A.2: forward end of bow section (nose tip)"/>
  </crossflow>
  <!-- Prestero models the propeller as constant thrust Xprop and torque Kprop at 1500 rpm.
       The model needs a law in n: T = T_nn n|n|, K_hull = hand Q_nn n|n|, with
       T_nn = Xprop / n_nominal^2, Q_nn = |Kprop| / n_nominal^2, hand = sign(Kprop), derived
       by the loader; exact at 1500 rpm, an assumption elsewhere (derived="true").
       Steady speed: Xprop = -Xuu u|u| gives u = sqrt(3.86/1.62) = 1.544 m/s (u_nominal). -->
  <propeller form="constant" derived="true">
    <thrust name="Xprop" value="3.86" unit="N" source="Prestero 2001 Table C.9 (p.109) / B.1 / 4.2" note="Eq.4.46 Xprop=-Xuu*u|u|. 3.86/1.62 -&gt; u=1.54 m/s (the Table 8.1 speed). Text eq.4.46 says u=1.51 m/s (-2.28*Xuu=3.69 N, the value scrimmage uses as thrust_max 3.6936)."/>
    <torque name="Kprop" value="-0.543" unit="N*m" source="Prestero 2001 Table C.9 / B.2 / 4.3" note="Eq.4.47: balances hydrostatic roll moment at phi=-5.3 deg (zg*W*sin(5.3 deg)=0.54)."/>
    <nominalSpeed name="n_nominal" value="1500" unit="rpm" source="Prestero 2001 Sec.4.6.1, Sec.7.2, Table 8.1 text" note="Propeller held at 1500 rpm in all field tests."/>
    <hullResistance name="Xuu" value="-1.62" unit="kg/m" source="Prestero 2001 Table C.1 (p.105), Table B.1 (p.103), Table 4.2" note="Term X=Xuu*u*|u|. Cross-check scrimmage -1.620. NOTE: -0.5*rho*cd*Af=-1.62 implies cd=0.11, not the 0.27 the text says it uses."/>
  </propeller>
  <!-- Four NACA 0012 fins in a cruciform at x_finpost, centre of pressure at the mean span
       position a_fin_roll_mean from the centre line. The rudder fins turn about +z, the
       stern planes about +y (right-hand rule), so that +delta_r gives +Y and +delta_s -Z at
       the tail, Prestero's signs. The zero coordinates put each fin on a centre plane. -->
  <fins>
    <fin label="upper_rudder" channel="delta_r" gain="1" axis="0 0 1">
      <x ref="x_finpost"/>
      <y name="upper_rudder_y" value="0" unit="m" note="on the vertical centre plane (cruciform)"/>
      <z ref="a_fin_roll_mean" negate="true"/>
      <area ref="S_fin"/>
      <liftSlope ref="CL_alpha"/>
    </fin>
    <fin label="lower_rudder" channel="delta_r" gain="1" axis="0 0 1">
      <x ref="x_finpost"/>
      <y name="lower_rudder_y" value="0" unit="m" note="on the vertical centre plane (cruciform)"/>
      <z ref="a_fin_roll_mean"/>
      <area ref="S_fin"/>
      <liftSlope ref="CL_alpha"/>
    </fin>
    <fin label="port_stern_plane" channel="delta_s" gain="1" axis="0 1 0">
      <x ref="x_finpost"/>
      <y ref="a_fin_roll_mean" negate="true"/>
      <z name="port_stern_plane_z" value="0" unit="m" note="on the horizontal centre plane (cruciform)"/>
      <area ref="S_fin"/>
      <liftSlope ref="CL_alpha"/>
    </fin>
    <fin label="starboard_stern_plane" channel="delta_s" gain="1" axis="0 1 0">
      <x ref="x_finpost"/>
      <y ref="a_fin_roll_mean"/>
      <z name="starboard_stern_plane_z" value="0" unit="m" note="on the horizontal centre plane (cruciform)"/>
      <area ref="S_fin"/>
      <liftSlope ref="CL_alpha"/>
    </fin>
  </fins>
  <!-- Fin limits: delta_max = 13.6 deg for both channels; ideal actuators (no rate limit, no
       lag): Prestero gives none. -->
  <actuators>
    <actuator channel="delta_r">
      <max name="delta_max" value="13.6" unit="deg" source="Prestero 2001 Table 2.2 / A.5 maximum fin angle (+1.36e+001)" note="scrimmage limits to 0.2373648 rad = 13.6 deg. Fossen MSS uses 20 deg (different model)."/>
    </actuator>
    <actuator channel="delta_s">
      <max ref="delta_max"/>
    </actuator>
  </actuators>
</coefficientSet>
