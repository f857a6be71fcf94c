<?xml version="1.0" encoding="UTF-8"?>
<!--
  NPS AUV II (Healey & Lienard 1993, as transcribed in Fossen's MSS npsauv.m), from
  tests/unit/data/npsauv2_healey.csv: same names and values (checked by
  tests/unit/test_coeffset_nps.c).

  Non-dimensional coefficients: unit="nondim" scale="k" means the model uses
  value * rho/2 * L^k (Fossen's prime system, r_k), L = 5.3 m from <scaling>, rho = 1025.
  Values are kept as printed so that an override is in the source's terms.

  How this set maps MSS npsauv.m onto the model, and what is deliberately different:
  - Rigid body: MSS writes the rigid-body Coriolis terms inside its hydrodynamic brackets
    ((m'+Xvr) v r, (Xwq-m') w q, (m' xG/L+Xqq) q^2, (Xpr-m' zG/L) p r in X; the
    -mass(u r - w p + ...) parts of Y, Z and the inertia products of K, M, N). Our model
    computes the rigid-body Coriolis separately from m, rG and the inertia tensor, so only
    the hydrodynamic coefficients (Xvr, Xwq, Xqq, Xpr, ...) are terms here.
  - Added-mass Coriolis: Healey's coefficients (Xwq, Xvr, Yr, Zq, Muq, Zvp, Mvp, ...) are
    whole hydrodynamic coefficients that already contain their added-mass (Munk) parts,
    and MSS uses M_A only in the mass matrix; it computes no separate C_A(nu) nu. This set
    follows MSS there: <addedMass coriolis="inTerms"> tells the model to skip the Kirchhoff
    F_I2 (vehicle_params.added_mass_coriolis_in_terms = 1) while M_A stays in the mass matrix
    and the current term -M_A [w x v_c; 0] stays. Computing F_I2 as well would count the
    Munk moment and the added-mass cross terms twice.
  - Where the model does NOT mirror MSS npsauv.m (rev. 2025-06-05), because MSS is wrong
    there (docs/model.md, "Formulas the code corrects"); with these three removed, a
    comparison made outside this repository found both models equal to 2e-7 m:
    1. heave rigid-body Coriolis: MSS adds +m(v p - u q + xG p r + yG q r - zG(p^2+q^2)) to
       Z (since its 2024 rewrite); the rigid-body equation gives the opposite sign, which the
       model's -C_RB(nu) nu has (MSS's Y row has the right sign);
    2. pitch: MSS writes -(Iz-Ix) p r in M; the rigid-body equation Iy dq + (Ix-Iz) r p = M
       gives +(Iz-Ix) p r;
    3. cross-flow strips: see the next item.
  - Bow planes: MSS has a port and a starboard bow plane (delta_bp, delta_bs) with
    per-plane coefficients (*db2). The model has one bow channel delta_b driving both, so
    the per-plane coefficients carry multiplicity="2" (two identical planes at delta_b).
  - Left out: Kprop (MSS codes r3*u^3*Kprop, not a moment dimensionally; its value is 0)
    and Xdbdb2 (only in the old MSS version, for a separate top/bottom bow-plane pair that
    the current MSS file dropped).
  - Propulsion: Healey's thrust-drag law X = r2 Cd0 (eta|eta| - 1) u^2, eta = 0.012 n/u
    (n in rad/s in MSS), maps exactly (for u > 0) onto T_nn n|n| + X_uu u|u| with
    T_nn = r2 Cd0 eta_gain^2 (2 pi)^2 (n in rev/s) and X_uu = -r2 Cd0, derived by the
    loader; the race correction eps multiplies the *n terms (family propulsion or fins).
  - Cross-flow (seed eq. 36a, law "two"): MSS sums 11 strips of width 0.53 m centred at
    x = -2.65 ... 2.65 m, which cover 5.83 m of a 5.3 m hull; the model integrates the same
    station table from -2.65 to 2.65 m by Gauss-Legendre, i.e. over the hull's 5.3 m. MSS
    therefore has 10 % more cross-flow drag for a uniform cross-flow, and in the steady turn
    of the turning circle 13-16 % more cross-flow Y and Z and 32 % more cross-flow yaw
    moment (the strips' sum of x^2 dx is 16.4 m^3 against 12.4 m^3). MSS's Cm uses
    (w + x q), which looks like a typo; the model uses (w - x q) throughout.
-->
<coefficientSet vehicle="NPSAUV2" version="1">
  <source>A. J. Healey and D. Lienard, Multivariable sliding mode control for autonomous diving and steering of unmanned underwater vehicles, IEEE J. Oceanic Eng. 18(3):327-339, 1993, as transcribed by T. I. Fossen in cybergalactic/MSS CRAFT/AUV/models/npsauv.m @6bca794 (rev. 2025-06-05), identical in the older MSS VESSEL library/npsauv.m @24e9ade; collected in npsauv2_healey.csv.</source>
  <conventions>
    <origin>Centre of buoyancy (xB = yB = zB = 0), amidships: the hull runs from x = -L/2 to +L/2.</origin>
    <axes>SNAME body axes: x forward, y starboard, z down; NED inertial frame. Products of inertia as MSS: the tensor is [Ix -Ixy -Ixz; -Ixy Iy -Iyz; -Ixz -Iyz Iz].</axes>
    <finSign channel="delta_r">Positive rudder gives +Y and -N (Ydr &gt; 0, Ndr &lt; 0): the vehicle turns to PORT.</finSign>
    <finSign channel="delta_s">Positive stern plane gives -Z and -M (Zds &lt; 0, Mds &lt; 0): nose down, the vehicle DIVES.</finSign>
    <finSign channel="delta_b">Positive bow planes (port and starboard together, each Zdb2, Mdb2) give -Z at the bow and +M (Mdb2 &gt; 0): nose up.</finSign>
  </conventions>
  <scaling>
    <length name="L" value="5.3" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
  </scaling>
  <rigidBody>
    <!-- mass = W/g = 5443.4 kg is derived, as MSS does (mass = W/g) -->
    <weight name="W" value="53400.0" unit="N" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <gravity name="g" value="9.81" unit="m/s^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Old MSS version used 9.8."/>
    <xG name="xG" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <yG name="yG" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <zG name="zG" value="0.061" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="CG 6.1 cm below CB"/>
    <Ixx name="Ix" value="2038.0" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <Iyy name="Iy" value="13587.0" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <Izz name="Iz" value="13587.0" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <Ixy name="Ixy" value="-13.58" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Product of inertia; MSS builds I_g=[Ix -Ixy -Ixz; -Ixy Iy -Iyz; -Ixz -Iyz Iz], i.e. off-diagonal tensor entries +13.58."/>
    <Ixz name="Ixz" value="-13.58" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Ixy"/>
    <Iyz name="Iyz" value="-13.58" unit="kg*m^2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Ixy"/>
  </rigidBody>
  <hydrostatics>
    <!-- neutrally buoyant: Vol = B/(rho g) = 5.311 m^3 is derived -->
    <buoyancy name="B" value="53400.0" unit="N" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Neutrally buoyant."/>
    <xB name="xB" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <yB name="yB" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <zB name="zB" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <density name="rho" value="1025.0" unit="kg/m^3" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="DISAGREEMENT: old MSS version used rho=1000 (changes every dimensional force by 2.5%)."/>
  </hydrostatics>
  <!-- M_A = r3 Tinv [-coefficients] Tinv, Tinv = diag(1,1,1,L,L,L): k = 3 for the
       translational block, 4 for the mixed, 5 for the rotational (Fossen's prime system). The pairs
       (Ypdot, Kvdot), (Yrdot, Nvdot), (Krdot, Npdot), (Zqdot, Mwdot) are equal, as M_A must
       be symmetric. -->
  <addedMass coriolis="inTerms">
    <entry name="Xudot" value="-0.0076" unit="nondim" scale="3" row="X" col="u" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Yvdot" value="-0.055" unit="nondim" scale="3" row="Y" col="v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Ypdot" value="0.00012" unit="nondim" scale="4" row="Y" col="p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Yrdot" value="0.0012" unit="nondim" scale="4" row="Y" col="r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Zwdot" value="-0.24" unit="nondim" scale="3" row="Z" col="w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Zqdot" value="-0.0068" unit="nondim" scale="4" row="Z" col="q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Kvdot" value="0.00012" unit="nondim" scale="4" row="K" col="v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Kpdot" value="-0.001" unit="nondim" scale="5" row="K" col="p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Krdot" value="-3.4e-05" unit="nondim" scale="5" row="K" col="r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Mwdot" value="-0.0068" unit="nondim" scale="4" row="M" col="w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Mqdot" value="-0.017" unit="nondim" scale="5" row="M" col="q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Nvdot" value="0.0012" unit="nondim" scale="4" row="N" col="v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Npdot" value="-3.4e-05" unit="nondim" scale="5" row="N" col="p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <entry name="Nrdot" value="-0.0034" unit="nondim" scale="5" row="N" col="r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
  </addedMass>
  <terms>
    <!-- X: hydrodynamic (MSS X_h without its rigid-body parts) -->
    <term name="Xvv" value="0.053" unit="nondim" scale="2" dof="X" family="damping" factors="v v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xww" value="0.17" unit="nondim" scale="2" dof="X" family="damping" factors="w w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xvr" value="0.02" unit="nondim" scale="3" dof="X" family="damping" factors="v r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Xwq"/>
    <term name="Xwq" value="-0.2" unit="nondim" scale="3" dof="X" family="damping" factors="w q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="MSS adds rigid-body terms inside the X bracket: r3*((m'+Xvr)*v*r+(Xwq-m')*w*q), m'=mass/r3."/>
    <term name="Xvp" value="-0.003" unit="nondim" scale="3" dof="X" family="damping" factors="v p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xqq" value="-0.015" unit="nondim" scale="4" dof="X" family="damping" factors="q q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="MSS: r4*((m'*xG/L+Xqq)*q^2 + ...)"/>
    <term name="Xrr" value="0.004" unit="nondim" scale="4" dof="X" family="damping" factors="r r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xpr" value="0.00075" unit="nondim" scale="4" dof="X" family="damping" factors="p r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xpp" value="0.007" unit="nondim" scale="4" dof="X" family="damping" factors="p p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <!-- X: control surfaces and race (MSS tau1) -->
    <term name="Xrdr" value="-0.001" unit="nondim" scale="3" dof="X" family="fins" factors="u r delta_r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xqds" value="0.025" unit="nondim" scale="3" dof="X" family="fins" factors="u q delta_s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xqdb2" value="-0.0013" unit="nondim" scale="3" dof="X" family="fins" factors="u q delta_b" multiplicity="2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="old MSS additionally had Xdbdb2=-4.0e-3 (u^2*db^2, r2) for a separate top/bottom bow plane input delta_b; removed in current MSS."/>
    <term name="Xvdr" value="0.0017" unit="nondim" scale="2" dof="X" family="fins" factors="u v delta_r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xwds" value="0.046" unit="nondim" scale="2" dof="X" family="fins" factors="u w delta_s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xwdb2" value="0.005" unit="nondim" scale="2" dof="X" family="fins" factors="u w delta_b" multiplicity="2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xdsds" value="-0.01" unit="nondim" scale="2" dof="X" family="fins" factors="u u delta_s delta_s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xdrdr" value="-0.01" unit="nondim" scale="2" dof="X" family="fins" factors="u u delta_r delta_r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xqdsn" value="0.002" unit="nondim" scale="3" dof="X" family="fins" factors="u q delta_s eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xwdsn" value="0.0035" unit="nondim" scale="2" dof="X" family="fins" factors="u w delta_s eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Xdsdsn" value="-0.0016" unit="nondim" scale="2" dof="X" family="fins" factors="u u delta_s delta_s eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <!-- Y: MSS Y_h without the rigid-body part, and tau2 -->
    <term name="Yv" value="-0.1" unit="nondim" scale="2" dof="Y" family="damping" factors="u v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Yvw" value="0.068" unit="nondim" scale="2" dof="Y" family="damping" factors="v w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Yp" value="0.003" unit="nondim" scale="3" dof="Y" family="damping" factors="u p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Yr" value="0.03" unit="nondim" scale="3" dof="Y" family="damping" factors="u r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Yvq" value="0.024" unit="nondim" scale="3" dof="Y" family="damping" factors="v q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Ywp" value="0.23" unit="nondim" scale="3" dof="Y" family="damping" factors="w p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Ywr" value="-0.019" unit="nondim" scale="3" dof="Y" family="damping" factors="w r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Ypq" value="0.004" unit="nondim" scale="4" dof="Y" family="damping" factors="p q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Yqr" value="-0.0065" unit="nondim" scale="4" dof="Y" family="damping" factors="q r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Ydr" value="0.027" unit="nondim" scale="2" dof="Y" family="fins" factors="u u delta_r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="+dr -&gt; +Y at stern and -N (Ndr&lt;0) -&gt; negative yaw rate (turn to PORT)."/>
    <!-- Z: MSS Z_h without the rigid-body part, and tau3 -->
    <term name="Zw" value="-0.3" unit="nondim" scale="2" dof="Z" family="damping" factors="u w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zvv" value="-0.068" unit="nondim" scale="2" dof="Z" family="damping" factors="v v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zq" value="-0.14" unit="nondim" scale="3" dof="Z" family="damping" factors="u q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zvp" value="-0.048" unit="nondim" scale="3" dof="Z" family="damping" factors="v p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zvr" value="0.045" unit="nondim" scale="3" dof="Z" family="damping" factors="v r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zpp" value="0.00013" unit="nondim" scale="4" dof="Z" family="damping" factors="p p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zpr" value="0.0067" unit="nondim" scale="4" dof="Z" family="damping" factors="p r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zrr" value="-0.0074" unit="nondim" scale="4" dof="Z" family="damping" factors="r r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zds" value="-0.073" unit="nondim" scale="2" dof="Z" family="fins" factors="u u delta_s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="+ds -&gt; -Z and -M (Mds&lt;0): nose down, dive."/>
    <term name="Zdb2" value="-0.013" unit="nondim" scale="2" dof="Z" family="fins" factors="u u delta_b" multiplicity="2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="per bow plane (port and starboard added); +db -&gt; -Z at bow and +M (Mdb2&gt;0): nose up."/>
    <term name="Zqn" value="-0.0029" unit="nondim" scale="3" dof="Z" family="propulsion" factors="u q eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zwn" value="-0.0051" unit="nondim" scale="2" dof="Z" family="propulsion" factors="u w eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Zdsn" value="-0.01" unit="nondim" scale="2" dof="Z" family="fins" factors="u u delta_s eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <!-- K: MSS K_h without the rigid-body part, and tau4 (Kprop left out, see above) -->
    <term name="Kv" value="0.0031" unit="nondim" scale="3" dof="K" family="damping" factors="u v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kvw" value="-0.19" unit="nondim" scale="3" dof="K" family="damping" factors="v w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kp" value="-0.011" unit="nondim" scale="4" dof="K" family="damping" factors="u p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kr" value="-0.00084" unit="nondim" scale="4" dof="K" family="damping" factors="u r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kvq" value="-0.0051" unit="nondim" scale="4" dof="K" family="damping" factors="v q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kwp" value="-0.00013" unit="nondim" scale="4" dof="K" family="damping" factors="w p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kwr" value="0.014" unit="nondim" scale="4" dof="K" family="damping" factors="w r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kpq" value="-6.9e-05" unit="nondim" scale="5" dof="K" family="damping" factors="p q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kqr" value="0.017" unit="nondim" scale="5" dof="K" family="damping" factors="q r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kdb2" value="0.0" unit="nondim" scale="3" dof="K" family="fins" factors="u u delta_b" multiplicity="2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Kpn" value="-0.00057" unit="nondim" scale="4" dof="K" family="propulsion" factors="u p eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <!-- M: MSS M_h without the rigid-body part, and tau5 -->
    <term name="Muw" value="0.1" unit="nondim" scale="3" dof="M" family="damping" factors="u w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mvv" value="-0.026" unit="nondim" scale="3" dof="M" family="damping" factors="v v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Muq" value="-0.068" unit="nondim" scale="4" dof="M" family="damping" factors="u q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mvp" value="0.0012" unit="nondim" scale="4" dof="M" family="damping" factors="v p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mvr" value="0.017" unit="nondim" scale="4" dof="M" family="damping" factors="v r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mpp" value="5.3e-05" unit="nondim" scale="5" dof="M" family="damping" factors="p p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mpr" value="0.005" unit="nondim" scale="5" dof="M" family="damping" factors="p r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mrr" value="0.0029" unit="nondim" scale="5" dof="M" family="damping" factors="r r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mds" value="-0.041" unit="nondim" scale="3" dof="M" family="fins" factors="u u delta_s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Zds"/>
    <term name="Mdb2" value="0.0035" unit="nondim" scale="3" dof="M" family="fins" factors="u u delta_b" multiplicity="2" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Zdb2"/>
    <term name="Mqn" value="-0.0016" unit="nondim" scale="4" dof="M" family="propulsion" factors="u q eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Mwn" value="-0.0029" unit="nondim" scale="3" dof="M" family="propulsion" factors="u w eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="old MSS before 2014 used Mwn*w*n; corrected to Mwn*w*u (A. Sundaresan 2014)."/>
    <term name="Mdsn" value="-0.0052" unit="nondim" scale="3" dof="M" family="fins" factors="u u delta_s eps" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <!-- N: MSS N_h without the rigid-body part, and tau6 -->
    <term name="Nv" value="-0.0074" unit="nondim" scale="3" dof="N" family="damping" factors="u v" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nvw" value="-0.027" unit="nondim" scale="3" dof="N" family="damping" factors="v w" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Np" value="-0.00084" unit="nondim" scale="4" dof="N" family="damping" factors="u p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nr" value="-0.016" unit="nondim" scale="4" dof="N" family="damping" factors="u r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nvq" value="-0.01" unit="nondim" scale="4" dof="N" family="damping" factors="v q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nwp" value="-0.017" unit="nondim" scale="4" dof="N" family="damping" factors="w p" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nwr" value="0.0074" unit="nondim" scale="4" dof="N" family="damping" factors="w r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Npq" value="-0.021" unit="nondim" scale="5" dof="N" family="damping" factors="p q" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Nqr" value="0.0027" unit="nondim" scale="5" dof="N" family="damping" factors="q r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <term name="Ndr" value="-0.013" unit="nondim" scale="3" dof="N" family="fins" factors="u u delta_r" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="see Ydr"/>
    <term name="Nprop" value="0.0" unit="nondim" scale="3" dof="N" family="propulsion" factors="u u" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
  </terms>
  <!-- Cross-flow drag, seed eq. (36a) with Cdy (sway, with h) and Cdz (heave, with b), over
       MSS's block hull b = h = 0.53 m at 11 stations (Healey's own b(x), h(x) table was not
       found; the CSV flags this approximation). On by default, as MSS always adds it. -->
  <crossflow kind="table" law="two" enabled="true" gaussPoints="16">
    <cdy name="Cdy" value="0.5" unit="1" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Cross-flow drag coefficient, sway (seed eq.36a)"/>
    <cdz name="Cdz" value="0.6" unit="1" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Cross-flow drag coefficient, heave"/>
    <station>
      <x name="station_01_x" value="-2.65" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_01_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_01_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_02_x" value="-2.12" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_02_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_02_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_03_x" value="-1.59" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_03_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_03_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_04_x" value="-1.06" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_04_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_04_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_05_x" value="-0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_05_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_05_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_06_x" value="0.0" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_06_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_06_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_07_x" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_07_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_07_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_08_x" value="1.06" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_08_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_08_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_09_x" value="1.59" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_09_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_09_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_10_x" value="2.12" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_10_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_10_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
    <station>
      <x name="station_11_x" value="2.65" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="cross-flow strip centre, w.r.t. CB"/>
      <h name="station_11_h" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's h(x)"/>
      <b name="station_11_b" value="0.53" unit="m" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="block approximation, not Healey's b(x)"/>
    </station>
  </crossflow>
  <!-- Healey's propulsion with the propeller-race correction eps (see the header comment).
       eta_gain is in m/rad: eta = eta_gain n[rad/s] / u is dimensionless (the CSV unit
       "s*m/rad" is a slip). n_max = 1500 rpm. u_steady = eta_gain 2 pi n = 1.885 m/s at 1500 rpm. -->
  <propeller form="healey">
    <Cd0 name="Cd0" value="0.00385" unit="1" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
    <etaGain name="eta_gain" value="0.012" unit="m/rad" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="n in rad/s in MSS (rpm converted by /60*2*pi before use). Whether Healey used rad/s or rpm is not verifiable here."/>
    <ctGain name="Ct_gain" value="0.008" unit="1" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="Ct=0.008*L^2*eta|eta|/2"/>
    <nMax name="n_max" value="1500" unit="rpm" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
  </propeller>
  <!-- +-20 deg on every channel, 0.1 s first-order lag (MSS 2024 rewrite). The bow channel
       uses delta_bp_max; delta_bs_max (starboard plane) is the same 20 deg. -->
  <actuators>
    <actuator channel="delta_r">
      <max name="delta_r_max" value="20.0" unit="deg" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
      <timeConstant name="T_actuator" value="0.1" unit="s" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="First-order actuator lag added in the 2024 MSS rewrite; not in old version."/>
    </actuator>
    <actuator channel="delta_s">
      <max name="delta_s_max" value="20.0" unit="deg" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794"/>
      <timeConstant ref="T_actuator"/>
    </actuator>
    <actuator channel="delta_b">
      <max name="delta_bp_max" value="20.0" unit="deg" source="Healey &amp; Lienard 1993 via MSS npsauv.m @6bca794" note="port bow plane"/>
      <timeConstant ref="T_actuator"/>
    </actuator>
  </actuators>
</coefficientSet>
