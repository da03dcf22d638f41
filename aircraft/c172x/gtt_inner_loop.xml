<?xml version="1.0"?>
<!--
  gtt_inner_loop: a bank and airspeed hold for JSBSim's stock c172x (the
  pinned jsbsim package's aircraft/c172x), written by the gtt project and
  attached by gtt to a composed copy of the model (aircraft/c172x/gtt.toml
  [model]); the package's files are not edited.

  Why it is needed. The c172x's own autopilots take no bank reference:
  systems/Autopilot.xml's roll-attitude mode (ap/roll-attitude-mode = 1)
  holds the roll angle its heading hold derives from
  guidance/angle-to-heading-rad, recomputed each frame from the heading
  setpoint, and c172ap.xml has a wing leveler, a heading hold and an
  altitude hold (it declares ap/airspeed_setpoint and ap/airspeed_hold but
  implements no airspeed hold). So this system adds:

    gtt/bank-cmd-rad       bank reference (limited to +-25 deg)
    gtt/airspeed-cmd-mps   indicated airspeed reference
    gtt/altitude-cmd-m     altitude reference above the ground
    gtt/engage             1: these loops fly the aircraft

  c172ap's altitude hold (a climb-rate loop without turn compensation)
  lost 19-33 m in a held 25 deg orbit at 50 m/s, against the 5 m of the
  check, so this system holds the altitude too, and c172ap's holds stay
  off.

  Bank: bank error -> PI -> minus roll-rate damping -> the pilot's aileron
  command fcs/aileron-cmd-norm (c172ap writes ap/aileron_cmd itself every
  frame, so that input is not free). Altitude: altitude error (PI) minus
  climb-rate feedback plus the pitch trim -> pitch command (+-10 deg);
  pitch error (PI) minus pitch-rate damping plus turn compensation
  k (1/cos(phi) - 1) -> the pilot's elevator command fcs/elevator-cmd-norm
  (on top of the trim's fcs/pitch-trim-cmd-norm; the c172x's positive
  elevator is nose down). Airspeed: throttle = trim + PI on the indicated
  airspeed error, into fcs/throttle-cmd-norm. All pass the pilot's
  commands through while disengaged, and sample their trims (pitch,
  throttle) on the engage edge (bumpless). This system runs after the model's flight
  control, so its commands act one 120 Hz frame later.

  Gains: chosen with `gtt aircraft check c172x` (aircraft/README.md).
-->
<system name="gtt_inner_loop">

  <property value="0"> gtt/engage </property>
  <property value="0"> gtt/bank-cmd-rad </property>
  <property value="50"> gtt/airspeed-cmd-mps </property>
  <property value="500"> gtt/altitude-cmd-m </property>
  <property value="0.6"> gtt/trim/throttle-norm </property>
  <property value="0"> gtt/trim/pitch-rad </property>
  <property value="0"> gtt/engaged-last </property>

  <property value="0.436332"> gtt/limit/bank-rad </property>
  <property value="3.0"> gtt/gain/bank-kp </property>
  <property value="0.3"> gtt/gain/bank-ki </property>
  <property value="0.7"> gtt/gain/roll-rate-kd </property>
  <property value="0.3"> gtt/gain/airspeed-kp </property>
  <property value="0.08"> gtt/gain/airspeed-ki </property>
  <property value="0.261799"> gtt/limit/pitch-rad </property>
  <property value="0.010"> gtt/gain/altitude-kp </property>
  <property value="0.001"> gtt/gain/altitude-ki </property>
  <property value="0.020"> gtt/gain/climb-rate-kd </property>
  <property value="2.0"> gtt/gain/pitch-kp </property>
  <property value="0.5"> gtt/gain/pitch-ki </property>
  <property value="0.5"> gtt/gain/pitch-rate-kd </property>
  <property value="0.3"> gtt/gain/turn-compensation </property>

  <channel name="gtt engagement">
    <fcs_function name="gtt/not-engaged">
      <description>-1 while disengaged: holds the integrators at zero</description>
      <function>
        <difference>
          <property>gtt/engage</property>
          <value> 1 </value>
        </difference>
      </function>
    </fcs_function>
    <fcs_function name="gtt/airspeed-mps">
      <function>
        <product>
          <property>velocities/vc-kts</property>
          <value> 0.514444 </value>
        </product>
      </function>
    </fcs_function>
    <switch name="gtt/trim/pitch-rad">
      <default value="gtt/trim/pitch-rad"/>
      <test logic="AND" value="attitude/theta-rad">
        gtt/engage GE 0.5
        gtt/engaged-last LT 0.5
      </test>
    </switch>
    <switch name="gtt/trim/throttle-norm">
      <default value="gtt/trim/throttle-norm"/>
      <test logic="AND" value="fcs/throttle-pos-norm">
        gtt/engage GE 0.5
        gtt/engaged-last LT 0.5
      </test>
    </switch>
  </channel>

  <channel name="gtt bank hold">
    <fcs_function name="gtt/bank-ref-rad">
      <function>
        <max>
          <product> <value> -1 </value> <property>gtt/limit/bank-rad</property> </product>
          <min>
            <property>gtt/limit/bank-rad</property>
            <property>gtt/bank-cmd-rad</property>
          </min>
        </max>
      </function>
    </fcs_function>
    <summer name="gtt/bank-error-rad">
      <input>gtt/bank-ref-rad</input>
      <input>-attitude/phi-rad</input>
    </summer>
    <pid name="gtt/bank-pi">
      <input>gtt/bank-error-rad</input>
      <kp>gtt/gain/bank-kp</kp>
      <ki>gtt/gain/bank-ki</ki>
      <trigger>gtt/not-engaged</trigger>
    </pid>
    <fcs_function name="gtt/aileron-demand-norm">
      <function>
        <difference>
          <property>gtt/bank-pi</property>
          <product>
            <property>gtt/gain/roll-rate-kd</property>
            <property>velocities/p-rad_sec</property>
          </product>
        </difference>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
    <switch name="gtt/aileron-out-norm">
      <default value="fcs/aileron-cmd-norm"/>
      <test value="gtt/aileron-demand-norm">
        gtt/engage GE 0.5
      </test>
      <output>fcs/aileron-cmd-norm</output>
    </switch>
  </channel>

  <channel name="gtt airspeed hold">
    <summer name="gtt/airspeed-error-mps">
      <input>gtt/airspeed-cmd-mps</input>
      <input>-gtt/airspeed-mps</input>
    </summer>
    <pid name="gtt/airspeed-pi">
      <input>gtt/airspeed-error-mps</input>
      <kp>gtt/gain/airspeed-kp</kp>
      <ki>gtt/gain/airspeed-ki</ki>
      <trigger>gtt/not-engaged</trigger>
    </pid>
    <summer name="gtt/throttle-demand-norm">
      <input>gtt/trim/throttle-norm</input>
      <input>gtt/airspeed-pi</input>
      <clipto> <min> 0 </min> <max> 1 </max> </clipto>
    </summer>
    <switch name="gtt/throttle-out-norm">
      <default value="fcs/throttle-cmd-norm"/>
      <test value="gtt/throttle-demand-norm">
        gtt/engage GE 0.5
      </test>
      <output>fcs/throttle-cmd-norm</output>
    </switch>
  </channel>

  <channel name="gtt altitude hold">
    <fcs_function name="gtt/altitude-error-m">
      <function>
        <difference>
          <property>gtt/altitude-cmd-m</property>
          <product> <property>position/h-agl-ft</property> <value> 0.3048 </value> </product>
        </difference>
      </function>
      <clipto> <min> -50 </min> <max> 50 </max> </clipto>
    </fcs_function>
    <pid name="gtt/altitude-pi">
      <input>gtt/altitude-error-m</input>
      <kp>gtt/gain/altitude-kp</kp>
      <ki>gtt/gain/altitude-ki</ki>
      <trigger>gtt/not-engaged</trigger>
    </pid>
    <fcs_function name="gtt/pitch-cmd-rad">
      <function>
        <sum>
          <property>gtt/trim/pitch-rad</property>
          <property>gtt/altitude-pi</property>
          <product>
            <value> -0.3048 </value>
            <property>gtt/gain/climb-rate-kd</property>
            <property>velocities/h-dot-fps</property>
          </product>
        </sum>
      </function>
      <clipto> <min> -0.261799 </min> <max> 0.261799 </max> </clipto>
    </fcs_function>
    <summer name="gtt/pitch-error-rad">
      <input>gtt/pitch-cmd-rad</input>
      <input>-attitude/theta-rad</input>
    </summer>
    <pid name="gtt/pitch-pi">
      <input>gtt/pitch-error-rad</input>
      <kp>gtt/gain/pitch-kp</kp>
      <ki>gtt/gain/pitch-ki</ki>
      <trigger>gtt/not-engaged</trigger>
    </pid>
    <fcs_function name="gtt/elevator-demand-norm">
      <description>Nose up is negative on the c172x</description>
      <function>
        <product>
          <value> -1 </value>
          <sum>
            <property>gtt/pitch-pi</property>
            <product>
              <value> -1 </value>
              <property>gtt/gain/pitch-rate-kd</property>
              <property>velocities/q-rad_sec</property>
            </product>
            <product>
              <property>gtt/gain/turn-compensation</property>
              <difference>
                <quotient> <value> 1 </value> <cos> <property>attitude/phi-rad</property> </cos> </quotient>
                <value> 1 </value>
              </difference>
            </product>
          </sum>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
    <switch name="gtt/elevator-out-norm">
      <default value="fcs/elevator-cmd-norm"/>
      <test value="gtt/elevator-demand-norm">
        gtt/engage GE 0.5
      </test>
      <output>fcs/elevator-cmd-norm</output>
    </switch>
  </channel>

  <channel name="gtt engagement memory">
    <pure_gain name="gtt/engaged-last">
      <input>gtt/engage</input>
      <gain>1</gain>
    </pure_gain>
  </channel>

</system>
