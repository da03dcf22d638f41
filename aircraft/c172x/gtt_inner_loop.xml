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
  frame, so that input is not free). Altitude and airspeed share the
  aircraft's energy, as a total-energy (TECS-like) design does: the
  throttle answers the total energy error, the airspeed error plus
  w_E g h_err / V (PI), less the inertial energy rate V-dot + g h-dot / V
  (damping), over the trim's throttle and a level-flight feed-forward
  under a reference slewed at 0.5 m/s^2, into fcs/throttle-cmd-norm; the
  pitch answers the energy distribution error, the altitude error less
  w_B V v_err / g (PI), minus climb-rate feedback plus the along-body
  acceleration (its rate), plus the pitch trim and the level-flight pitch
  schedule -> pitch command (+-15 deg); pitch error (PI) minus pitch-rate
  damping plus turn compensation k (1/cos(phi) - 1), scaled by the trim's
  dynamic pressure over the present one -> the pilot's elevator command
  fcs/elevator-cmd-norm (on top of the trim's fcs/pitch-trim-cmd-norm; the
  c172x's positive elevator is nose down). All pass
  the pilot's commands through while disengaged, and sample their trims
  (pitch, throttle, airspeed, alpha) on the engage edge (bumpless). This
  system runs after the model's flight control, so its commands act one
  120 Hz frame later.

  What each part is for (`gtt aircraft check c172x`, aircraft/README.md):
  - Anti-windup on the airspeed, altitude and pitch integrators (each
    pid's trigger: non-zero holds it, negative resets it): held while the
    demand it feeds sat at its limit and the error pushes further. The
    throttle PI had none: a 50 -> 55 m/s step saturated it at full and the
    wound integrator took 27.7 s to settle, against the 17.8 s the
    engine's full thrust plus 10 s allows.
  - The pitch loop's gain scheduled on dynamic pressure: the elevator's
    authority falls with V^2, so gains chosen at 50 m/s left the pitch
    loop a fifth as stiff at 22 m/s; in the slow deceleration to the
    stall the altitude sank the check's 5 m at alpha 10.6 deg, before the
    model's CLmax, and the check measured the loop, not the stall.
  - The level-flight pitch schedule: the model's level alpha goes as
    -1.9 deg + 7125 / V^2 (V indicated, m/s; fitted to its slow
    deceleration, 0.95 deg at 50 m/s, 9.5 deg at 25 m/s), so the pitch
    reference follows the airspeed reference by that law, floored at
    22 m/s, and the altitude integrator carries only the residual.
  - The throttle feed-forward: 0.017 per m/s of reference above the trim
    airspeed (the level-flight throttle from 0.74 at 50 m/s to full at
    65 m/s), floored at 30 m/s where the drag curve turns up.

  - The energy sharing: in light turbulence the gusts along the path
    move the airspeed 1.4-1.9 m/s within a second at 50 m/s, and the
    fixed-pitch propeller brings 63 % of a thrust change in 1.47 s, so a
    throttle-only hold missed the bank step's raw airspeed (3.28 m/s
    against 1.5) and the orbit's 2 s mean (1.86 against 1); with that lag
    even an ideal throttle-only hold misses both (aircraft/README.md).
    The pitch trades altitude for the airspeed meanwhile (w_B V / g:
    19 m per m/s at 50 m/s, against the altitude kp 0.02 rad/m), and the
    throttle repays the energy. The airspeed error the pitch trades is
    limited to +-4 m/s and faded out while the throttle stays saturated
    (a 10 s lag on the saturation): an error the engine cannot remove
    (the maximum-speed flight's unreachable reference) would otherwise
    dive the aircraft, as it did to the ground in the check.
  - The throttle's energy-rate damping: the throttle followed the gusts'
    raw airspeed from idle to full every few seconds, and the propeller,
    spun down at idle, met the bank step's added drag late.

  Gains: chosen with `gtt aircraft check c172x` (aircraft/README.md): bank
  kp 4.0 and roll-rate 1.0 (3.0 and 0.7 overshot the bank step by 16 %
  in light turbulence, the bound 15 %). The energy loops' gains were
  searched in plain JSBSim on the check's turbulent bank step, orbit and
  airspeed step (seed 11), for the largest margin to every bound: energy
  kp 0.85 and ki 0.04 per m/s, w_E 0.6, energy-rate damping 1.1 per
  m/s^2; w_B 3.8, altitude kp 0.02 rad/m, climb rate 0.013, acceleration
  0.2 rad per m/s^2; pitch kp 1.3, pitch rate 0.85. The largest
  turbulent figure is then 94 % of its bound (the bank step's raw
  airspeed, 1.41 against 1.5 m/s), the orbit's elevator 9.4 deg against
  10; in other turbulence seeds the bank step's airspeed and the orbit's
  altitude are not always held (aircraft/README.md).
-->
<system name="gtt_inner_loop">

  <property value="0"> gtt/engage </property>
  <property value="0"> gtt/bank-cmd-rad </property>
  <property value="50"> gtt/airspeed-cmd-mps </property>
  <property value="500"> gtt/altitude-cmd-m </property>
  <property value="0.6"> gtt/trim/throttle-norm </property>
  <property value="0"> gtt/trim/pitch-rad </property>
  <property value="50"> gtt/trim/airspeed-mps </property>
  <property value="0"> gtt/trim/alpha-rad </property>
  <property value="0"> gtt/engaged-last </property>

  <property value="0.436332"> gtt/limit/bank-rad </property>
  <property value="4.0"> gtt/gain/bank-kp </property>
  <property value="0.3"> gtt/gain/bank-ki </property>
  <property value="1.0"> gtt/gain/roll-rate-kd </property>
  <!-- airspeed-kp and airspeed-ki act on the total energy error, in m/s -->
  <property value="0.85"> gtt/gain/airspeed-kp </property>
  <property value="0.04"> gtt/gain/airspeed-ki </property>
  <property value="0.017"> gtt/gain/airspeed-ff </property>
  <property value="0.261799"> gtt/limit/pitch-rad </property>
  <property value="0.02"> gtt/gain/altitude-kp </property>
  <property value="0.001"> gtt/gain/altitude-ki </property>
  <property value="0.013"> gtt/gain/climb-rate-kd </property>
  <property value="1.3"> gtt/gain/pitch-kp </property>
  <property value="0.5"> gtt/gain/pitch-ki </property>
  <property value="0.85"> gtt/gain/pitch-rate-kd </property>
  <property value="0.3"> gtt/gain/turn-compensation </property>
  <property value="0.0332"> gtt/gain/alpha-zero-lift-offset-rad </property>
  <property value="0.6"> gtt/gain/energy-altitude-weight </property>
  <property value="3.8"> gtt/gain/balance-airspeed-weight </property>
  <property value="0.2"> gtt/gain/balance-accel-kd </property>
  <property value="1.1"> gtt/gain/energy-rate-kd </property>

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
    <switch name="gtt/trim/airspeed-mps">
      <default value="gtt/trim/airspeed-mps"/>
      <test logic="AND" value="gtt/airspeed-mps">
        gtt/engage GE 0.5
        gtt/engaged-last LT 0.5
      </test>
    </switch>
    <switch name="gtt/trim/alpha-rad">
      <default value="gtt/trim/alpha-rad"/>
      <test logic="AND" value="aero/alpha-rad">
        gtt/engage GE 0.5
        gtt/engaged-last LT 0.5
      </test>
    </switch>
    <fcs_function name="gtt/q-schedule">
      <description>Dynamic pressure at the trim over the dynamic pressure now</description>
      <function>
        <quotient>
          <product> <property>gtt/trim/airspeed-mps</property> <property>gtt/trim/airspeed-mps</property> </product>
          <product>
            <max> <property>gtt/airspeed-mps</property> <value> 18 </value> </max>
            <max> <property>gtt/airspeed-mps</property> <value> 18 </value> </max>
          </product>
        </quotient>
      </function>
      <clipto> <min> 0.5 </min> <max> 8 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="gtt references">
    <actuator name="gtt/airspeed-ref-mps">
      <description>The airspeed reference, slewed at 0.5 m/s^2 (the c172x
        accelerates at about 0.6 m/s^2 at full throttle from 50 m/s, so a
        faster reference only winds the loop up); initialised to the
        command by the trim</description>
      <input>gtt/airspeed-cmd-mps</input>
      <rate_limit> 0.5 </rate_limit>
    </actuator>
    <fcs_function name="gtt/pitch-schedule-rad">
      <description>Level-flight alpha at the airspeed reference minus at the
        trim: (alpha_trim + 1.9 deg) ((V_trim / V_ref)^2 - 1), from the
        model's level alpha -1.9 deg + 7125 / V^2</description>
      <function>
        <product>
          <sum> <property>gtt/trim/alpha-rad</property> <property>gtt/gain/alpha-zero-lift-offset-rad</property> </sum>
          <difference>
            <quotient>
              <product> <property>gtt/trim/airspeed-mps</property> <property>gtt/trim/airspeed-mps</property> </product>
              <product>
                <max> <property>gtt/airspeed-ref-mps</property> <value> 22 </value> </max>
                <max> <property>gtt/airspeed-ref-mps</property> <value> 22 </value> </max>
              </product>
            </quotient>
            <value> 1 </value>
          </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="gtt/altitude-error-m">
      <function>
        <difference>
          <property>gtt/altitude-cmd-m</property>
          <product> <property>position/h-agl-ft</property> <value> 0.3048 </value> </product>
        </difference>
      </function>
      <clipto> <min> -50 </min> <max> 50 </max> </clipto>
    </fcs_function>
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
      <input>gtt/airspeed-ref-mps</input>
      <input>-gtt/airspeed-mps</input>
    </summer>
    <fcs_function name="gtt/energy-error-mps">
      <description>The total energy error in airspeed units: the airspeed
        error plus the altitude error's weighted share, g h_err / V</description>
      <function>
        <sum>
          <property>gtt/airspeed-error-mps</property>
          <quotient>
            <product>
              <property>gtt/gain/energy-altitude-weight</property>
              <value> 9.80665 </value>
              <property>gtt/altitude-error-m</property>
            </product>
            <max> <property>gtt/airspeed-ref-mps</property> <value> 18 </value> </max>
          </quotient>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="gtt/throttle-windup">
      <function>
        <ifthen>
          <lt> <property>gtt/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <property>gtt/energy-error-mps</property> <value> 0 </value> </gt>
                <ge> <property>gtt/throttle-unlimited</property> <value> 1 </value> </ge>
              </and>
              <and>
                <lt> <property>gtt/energy-error-mps</property> <value> 0 </value> </lt>
                <le> <property>gtt/throttle-unlimited</property> <value> 0 </value> </le>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="gtt/airspeed-pi">
      <input>gtt/energy-error-mps</input>
      <kp>gtt/gain/airspeed-kp</kp>
      <ki>gtt/gain/airspeed-ki</ki>
      <trigger>gtt/throttle-windup</trigger>
    </pid>
    <fcs_function name="gtt/throttle-feedforward">
      <function>
        <product>
          <property>gtt/gain/airspeed-ff</property>
          <difference>
            <max> <property>gtt/airspeed-ref-mps</property> <value> 30 </value> </max>
            <property>gtt/trim/airspeed-mps</property>
          </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="gtt/energy-rate-damping">
      <description>The inertial energy rate in airspeed units, V-dot + g
        h-dot / V, times its gain</description>
      <function>
        <product>
          <value> 0.3048 </value>
          <property>gtt/gain/energy-rate-kd</property>
          <sum>
            <property>accelerations/udot-ft_sec2</property>
            <quotient>
              <product> <value> 9.80665 </value> <property>velocities/h-dot-fps</property> </product>
              <max> <property>gtt/airspeed-ref-mps</property> <value> 18 </value> </max>
            </quotient>
          </sum>
        </product>
      </function>
    </fcs_function>
    <summer name="gtt/throttle-unlimited">
      <input>gtt/trim/throttle-norm</input>
      <input>gtt/throttle-feedforward</input>
      <input>gtt/airspeed-pi</input>
      <input>-gtt/energy-rate-damping</input>
    </summer>
    <pure_gain name="gtt/throttle-demand-norm">
      <input>gtt/throttle-unlimited</input>
      <gain>1</gain>
      <clipto> <min> 0 </min> <max> 1 </max> </clipto>
    </pure_gain>
    <switch name="gtt/throttle-out-norm">
      <default value="fcs/throttle-cmd-norm"/>
      <test value="gtt/throttle-demand-norm">
        gtt/engage GE 0.5
      </test>
      <output>fcs/throttle-cmd-norm</output>
    </switch>
  </channel>

  <channel name="gtt altitude hold">
    <fcs_function name="gtt/throttle-saturated">
      <description>1 while the throttle demand sits at a limit the energy
        error pushes it against</description>
      <function>
        <ifthen>
          <or>
            <and>
              <gt> <property>gtt/energy-error-mps</property> <value> 0 </value> </gt>
              <ge> <property>gtt/throttle-unlimited</property> <value> 1 </value> </ge>
            </and>
            <and>
              <lt> <property>gtt/energy-error-mps</property> <value> 0 </value> </lt>
              <le> <property>gtt/throttle-unlimited</property> <value> 0 </value> </le>
            </and>
          </or>
          <value> 1 </value>
          <value> 0 </value>
        </ifthen>
      </function>
    </fcs_function>
    <lag_filter name="gtt/throttle-saturated-lag">
      <input>gtt/throttle-saturated</input>
      <c1> 0.1 </c1>
    </lag_filter>
    <fcs_function name="gtt/balance-airspeed-error-mps">
      <description>The airspeed error the pitch trades altitude for: limited
        to the gusts' band (4 m/s), and faded out while the throttle
        stays saturated (an error the engine cannot remove is not traded
        against the altitude: an unreachable reference would dive it)</description>
      <function>
        <product>
          <max> <value> -4 </value> <min> <value> 4 </value> <property>gtt/airspeed-error-mps</property> </min> </max>
          <difference> <value> 1 </value> <property>gtt/throttle-saturated-lag</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="gtt/balance-error-m">
      <description>The energy distribution error in altitude units: the
        altitude error less the airspeed error's weighted share,
        V v_err / g</description>
      <function>
        <difference>
          <property>gtt/altitude-error-m</property>
          <quotient>
            <product>
              <property>gtt/gain/balance-airspeed-weight</property>
              <property>gtt/balance-airspeed-error-mps</property>
              <max> <property>gtt/airspeed-ref-mps</property> <value> 18 </value> </max>
            </product>
            <value> 9.80665 </value>
          </quotient>
        </difference>
      </function>
      <clipto> <min> -50 </min> <max> 50 </max> </clipto>
    </fcs_function>
    <fcs_function name="gtt/altitude-windup">
      <function>
        <ifthen>
          <lt> <property>gtt/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <property>gtt/balance-error-m</property> <value> 0 </value> </gt>
                <or>
                  <ge> <property>gtt/pitch-cmd-unlimited-rad</property> <property>gtt/limit/pitch-rad</property> </ge>
                  <le> <property>gtt/elevator-unlimited-norm</property> <value> -1 </value> </le>
                </or>
              </and>
              <and>
                <lt> <property>gtt/balance-error-m</property> <value> 0 </value> </lt>
                <or>
                  <le> <property>gtt/pitch-cmd-unlimited-rad</property> <product> <value> -1 </value> <property>gtt/limit/pitch-rad</property> </product> </le>
                  <ge> <property>gtt/elevator-unlimited-norm</property> <value> 1 </value> </ge>
                </or>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="gtt/altitude-pi">
      <input>gtt/balance-error-m</input>
      <kp>gtt/gain/altitude-kp</kp>
      <ki>gtt/gain/altitude-ki</ki>
      <trigger>gtt/altitude-windup</trigger>
    </pid>
    <fcs_function name="gtt/pitch-cmd-unlimited-rad">
      <function>
        <sum>
          <property>gtt/trim/pitch-rad</property>
          <property>gtt/pitch-schedule-rad</property>
          <property>gtt/altitude-pi</property>
          <product>
            <value> -0.3048 </value>
            <property>gtt/gain/climb-rate-kd</property>
            <property>velocities/h-dot-fps</property>
          </product>
          <product>
            <value> 0.3048 </value>
            <property>gtt/gain/balance-accel-kd</property>
            <property>accelerations/udot-ft_sec2</property>
          </product>
        </sum>
      </function>
    </fcs_function>
    <pure_gain name="gtt/pitch-cmd-rad">
      <input>gtt/pitch-cmd-unlimited-rad</input>
      <gain>1</gain>
      <clipto> <min> -0.261799 </min> <max> 0.261799 </max> </clipto>
    </pure_gain>
    <summer name="gtt/pitch-error-rad">
      <input>gtt/pitch-cmd-rad</input>
      <input>-attitude/theta-rad</input>
    </summer>
    <fcs_function name="gtt/pitch-windup">
      <function>
        <ifthen>
          <lt> <property>gtt/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <property>gtt/pitch-error-rad</property> <value> 0 </value> </gt>
                <le> <property>gtt/elevator-unlimited-norm</property> <value> -1 </value> </le>
              </and>
              <and>
                <lt> <property>gtt/pitch-error-rad</property> <value> 0 </value> </lt>
                <ge> <property>gtt/elevator-unlimited-norm</property> <value> 1 </value> </ge>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="gtt/pitch-pi">
      <input>gtt/pitch-error-rad</input>
      <kp>gtt/gain/pitch-kp</kp>
      <ki>gtt/gain/pitch-ki</ki>
      <trigger>gtt/pitch-windup</trigger>
    </pid>
    <fcs_function name="gtt/elevator-unlimited-norm">
      <description>Nose up is negative on the c172x</description>
      <function>
        <product>
          <value> -1 </value>
          <property>gtt/q-schedule</property>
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
    </fcs_function>
    <pure_gain name="gtt/elevator-demand-norm">
      <input>gtt/elevator-unlimited-norm</input>
      <gain>1</gain>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </pure_gain>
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
