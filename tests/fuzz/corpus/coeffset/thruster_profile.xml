<?xml version="1.0" encoding="UTF-8"?>
<!-- Synthetic test vehicle (not a real one) exercising what the shipped sets do not use:
     a density profile with hull compressibility, a K_T/K_Q propeller with wake and thrust
     deduction, two through-body thrusters (K_T form and direct form in N/rpm^2), a
     lift/drag fin with drag and stall, a rate-limited lagged actuator, products of inertia,
     constants with ref/negate. -->
<coefficientSet vehicle="TestThrusterProfile" version="1">
  <source>synthetic test data for tests/unit/test_coeffset_profile.c</source>
  <conventions>
    <origin>centre of buoyancy</origin>
    <axes>SNAME: x forward, y starboard, z down</axes>
    <finSign channel="delta_r">positive rudder turns the fin about +z: +Y at the tail, turns to port</finSign>
  </conventions>
  <constants>
    <constant name="fin_arm" value="0.9" unit="m" note="distance of the rudder aft of the CB"/>
  </constants>
  <rigidBody>
    <mass name="m" value="100" unit="kg"/>
    <gravity name="g" value="9.81" unit="m/s^2"/>
    <xG name="xg" value="0.01" unit="m"/>
    <yG name="yg" value="0" unit="m"/>
    <zG name="zg" value="0.05" unit="m"/>
    <Ixx name="Ixx" value="5" unit="kg*m^2"/>
    <Iyy name="Iyy" value="40" unit="kg*m^2"/>
    <Izz name="Izz" value="40" unit="kg*m^2"/>
    <Ixy name="Ixy" value="0.5" unit="kg*m^2"/>
  </rigidBody>
  <hydrostatics>
    <volume name="Vol" value="0.1" unit="m^3"/>
    <xB name="xb" value="0" unit="m"/>
    <yB name="yb" value="0" unit="m"/>
    <zB name="zb" value="0" unit="m"/>
    <densityProfile>
      <row><depth name="z_1" value="0" unit="m"/><density name="rho_1" value="1020" unit="kg/m^3"/></row>
      <row><depth name="z_2" value="100" unit="m"/><density name="rho_2" value="1025" unit="kg/m^3"/></row>
      <row><depth name="z_3" value="1000" unit="m"/><density name="rho_3" value="1028" unit="kg/m^3"/></row>
    </densityProfile>
    <compressibility name="kappa_hull" value="3e-10" unit="1/Pa"/>
  </hydrostatics>
  <addedMass>
    <entry name="Xudot" row="X" col="u" value="-5" unit="kg"/>
    <entry name="Yvdot" row="Y" col="v" value="-80" unit="kg"/>
    <entry name="Zwdot" row="Z" col="w" value="-80" unit="kg"/>
    <entry name="Kpdot" row="K" col="p" value="-0.5" unit="kg*m^2/rad"/>
    <entry name="Mqdot" row="M" col="q" value="-20" unit="kg*m^2/rad"/>
    <entry name="Nrdot" row="N" col="r" value="-20" unit="kg*m^2/rad"/>
  </addedMass>
  <terms>
    <term name="Yvv" value="-300" unit="kg/m" dof="Y" family="damping" factors="v |v|"/>
    <term name="Ycubic" value="-50" unit="kg*s/m^2" dof="Y" family="damping" factors="v v v" note="a cubic term needs only a line"/>
  </terms>
  <propeller form="ktkq" hand="right">
    <diameter name="D_prop" value="0.2" unit="m"/>
    <a1 name="KT_a1" value="0.4" unit="1"/>
    <a2 name="KT_a2" value="-0.3" unit="1"/>
    <b1 name="KQ_b1" value="0.05" unit="1"/>
    <b2 name="KQ_b2" value="-0.04" unit="1"/>
    <wake name="w_wake" value="0.1" unit="1"/>
    <thrustDeduction name="t_ded" value="0.15" unit="1"/>
    <hullResistance name="Xuu" value="-20" unit="kg/m"/>
    <nMax name="n_prop_max" value="2400" unit="rpm"/>
  </propeller>
  <thrusters>
    <thruster name="bow_tunnel" form="ktkq" axis="0 1 0">
      <x name="bow_tunnel_x" value="0.8" unit="m"/>
      <y name="bow_tunnel_y" value="0" unit="m"/>
      <z name="bow_tunnel_z" value="0" unit="m"/>
      <diameter name="bow_tunnel_D" value="0.1" unit="m"/>
      <a1 name="bow_tunnel_a1" value="0.3" unit="1"/>
      <a2 name="bow_tunnel_a2" value="-0.2" unit="1"/>
      <nMax name="bow_tunnel_nmax" value="3000" unit="rpm"/>
    </thruster>
    <thruster name="stern_vertical" form="direct" axis="0 0 -1">
      <x ref="fin_arm" negate="true"/>
      <y name="stern_vertical_y" value="0" unit="m"/>
      <z name="stern_vertical_z" value="0.05" unit="m"/>
      <Tnn name="stern_vertical_Tnn" value="0.002" unit="N/rpm^2"/>
    </thruster>
  </thrusters>
  <fins>
    <fin label="rudder" channel="delta_r" gain="1" axis="0 0 1">
      <x ref="fin_arm" negate="true"/>
      <y name="rudder_y" value="0" unit="m"/>
      <z name="rudder_z" value="0.15" unit="m"/>
      <area name="rudder_area" value="0.02" unit="m^2"/>
      <liftSlope name="rudder_cla" value="3.0" unit="1/rad"/>
      <dragZero name="rudder_cd0" value="0.01" unit="1"/>
      <dragInduced name="rudder_cdk" value="0.1" unit="1"/>
      <stallAngle name="rudder_stall" value="15" unit="deg"/>
    </fin>
  </fins>
  <actuators>
    <actuator channel="delta_r">
      <max name="rudder_max" value="25" unit="deg"/>
      <rateLimit name="rudder_rate" value="10" unit="deg/s"/>
      <timeConstant name="rudder_tau" value="0.2" unit="s"/>
    </actuator>
  </actuators>
</coefficientSet>
