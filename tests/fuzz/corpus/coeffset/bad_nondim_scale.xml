<?xml version="1.0" encoding="UTF-8"?>
<!-- Minimal valid coefficient set: the base the bad_*.xml test files are made from. -->
<coefficientSet vehicle="Minimal" version="1">
  <source>synthetic test vehicle, not a real one</source>
  <conventions>
    <origin>centre of buoyancy</origin>
    <axes>SNAME: x forward, y starboard, z down</axes>
    <finSign channel="delta_r">positive rudder gives +Y at the tail (test)</finSign>
  </conventions>
  <scaling>
    <length name="L" value="1.3" unit="m"/>
  </scaling>
  <rigidBody>
    <mass name="m" value="30" unit="kg"/>
    <gravity name="g" value="9.81" unit="m/s^2"/>
    <xG name="xg" value="0" unit="m"/>
    <yG name="yg" value="0" unit="m"/>
    <zG name="zg" value="0.02" unit="m"/>
    <Ixx name="Ixx" value="0.2" unit="kg*m^2"/>
    <Iyy name="Iyy" value="3.5" unit="kg*m^2"/>
    <Izz name="Izz" value="3.5" unit="kg*m^2"/>
  </rigidBody>
  <hydrostatics>
    <buoyancy name="B" value="300" unit="N"/>
    <xB name="xb" value="0" unit="m"/>
    <yB name="yb" value="0" unit="m"/>
    <zB name="zb" value="0" unit="m"/>
    <density name="rho" value="1025" unit="kg/m^3"/>
  </hydrostatics>
  <addedMass>
    <entry name="Xudot" row="X" col="u" value="-1" unit="kg"/>
    <entry name="Yvdot" row="Y" col="v" value="-35" unit="kg"/>
    <entry name="Yrdot" row="Y" col="r" value="1.9" unit="kg*m/rad"/>
    <entry name="Nvdot" row="N" col="v" value="1.9" unit="kg*m"/>
    <entry name="Zwdot" row="Z" col="w" value="-35" unit="kg"/>
    <entry name="Kpdot" row="K" col="p" value="-0.07" unit="kg*m^2/rad"/>
    <entry name="Mqdot" row="M" col="q" value="-4.9" unit="kg*m^2/rad"/>
    <entry name="Nrdot" row="N" col="r" value="-4.9" unit="kg*m^2/rad"/>
  </addedMass>
  <terms>
    <term name="Yvv" value="-1300" unit="kg/m" dof="Y" family="damping" factors="v |v|"/>
    <term name="Nrr" value="-0.016" unit="nondim" scale="4" dof="N" family="damping" factors="r |r|"/>
    <term name="Yuudr" value="9.6" unit="kg/(m*rad)" dof="Y" family="fins" factors="u u delta_r"/>
  </terms>
  <propeller form="direct" hand="right">
    <Tnn name="T_nn" value="0.006" unit="N*s^2"/>
    <Qnn name="Q_nn" value="0.0009" unit="N*m*s^2"/>
    <hullResistance name="Xuu" value="-1.6" unit="kg/m"/>
  </propeller>
  <actuators>
    <actuator channel="delta_r">
      <max name="delta_max" value="13.6" unit="deg"/>
    </actuator>
  </actuators>
</coefficientSet>
