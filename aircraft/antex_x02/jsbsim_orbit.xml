<?xml version="1.0"?>
<!--
  antex_x02 in plain JSBSim, no gtt: trimmed, its autopilot engaged
  through the four contract properties only, a 25 deg orbit, then an
  airspeed step from 18 to 22 m/s in the orbit. Run it from the
  repository root with the pinned package's jsbsim command (the command
  line is in aircraft/README.md); it writes jsbsim_orbit.csv (10 Hz) in
  the current folder.
-->
<runscript name="antex_x02: trim, engage, 25 deg orbit, airspeed step">
  <use aircraft="antex_x02" initialize="reset_orbit"/>
  <run start="0.0" end="160.0" dt="0.0083333333333333">

    <event name="Spin the propeller up">
      <!-- JSBSim's propeller starts at rest, and its first step at a
           trim throttle is a torque spike that tumbles a 10 kg airframe:
           ramp the throttle from zero over 2 s instead (gtt's start does
           the same, aircraft/antex_x02/gtt.toml [start]). -->
      <condition> simulation/sim-time-sec ge 0.0 </condition>
      <set name="fcs/throttle-cmd-norm" value="0.4" action="FG_RAMP" tc="2.0"/>
    </event>

    <event name="Trim, then engage holding the trimmed state">
      <!-- The trim starts again from reset_orbit.xml's state, with the
           propeller now turning. -->
      <condition> simulation/sim-time-sec ge 2.5 </condition>
      <set name="simulation/do_simple_trim" value="0"/>
      <set name="ap/altitude-cmd-m" value="200.0"/>
      <set name="ap/airspeed-cmd-mps" value="18.0"/>
      <set name="ap/bank-cmd-rad" value="0.0"/>
      <set name="ap/engage" value="1"/>
      <notify>
        <property> velocities/vc-kts </property>
        <property> position/h-agl-ft </property>
      </notify>
    </event>

    <event name="Orbit: bank 25 deg">
      <condition> simulation/sim-time-sec ge 20.0 </condition>
      <set name="ap/bank-cmd-rad" value="0.436332"/>
      <notify/>
    </event>

    <event name="Airspeed step to 22 m/s in the orbit">
      <condition> simulation/sim-time-sec ge 90.0 </condition>
      <set name="ap/airspeed-cmd-mps" value="22.0"/>
      <notify/>
    </event>

  </run>

  <output name="jsbsim_orbit.csv" type="CSV" rate="10">
    <property> ap/engage </property>
    <property> ap/bank-cmd-rad </property>
    <property> attitude/phi-rad </property>
    <property> ap/airspeed-cmd-mps </property>
    <property> velocities/vc-kts </property>
    <property> position/h-agl-ft </property>
    <property> ap/trim/airspeed-mps </property>
    <property> ap/trim/throttle-norm </property>
    <property> fcs/left-aileron-pos-rad </property>
    <property> fcs/elevator-pos-rad </property>
    <property> fcs/throttle-pos-norm </property>
  </output>
</runscript>
