<?xml version="1.0"?>
<!--
  piccolo_autopilot: a Piccolo-like inner loop for antex_x02, written by the
  gtt project. It takes the references the seed's Piccolo II took from the
  ground station and flies the aircraft:

    ap/bank-cmd-rad       bank reference (limited to +-25 deg here too)
    ap/airspeed-cmd-mps   indicated airspeed reference
    ap/altitude-cmd-m     altitude reference above the ground
    ap/engage             1: the autopilot flies; 0: fcs/*-cmd-norm pass through

  Loops (gains and their tuning: aircraft/README.md):
    bank:     bank error -> roll-rate command (PI, limited +-1 rad/s, plus
              the steady turn's own roll rate) -> aileron (proportional on
              roll-rate error, plus the aileron a steady turn needs)
    yaw:      rudder from yaw-rate error against the coordinated-turn rate
              r_ref = g sin(phi) / V (yaw damper), plus a PI on the lateral
              load factor that centres the ball (turn coordinator: a
              coordinated turn has no side force, which zero sideslip alone
              does not give)
    altitude: altitude error and climb rate -> pitch command (PI + rate,
              limited +-15 deg) -> elevator (PI on pitch error, pitch-rate
              damping, turn compensation k (1/cos(phi) - 1))
    airspeed: throttle feed-forward from the commanded airspeed (the
              level-flight throttle of this model, a quadratic through its
              trims at 18, 22 and 27 m/s: 0.371, 0.568, 0.981), plus a PI
              on the indicated airspeed error

  Anti-windup, on every integrator (each pid's trigger, channel by
  channel below): an integrator is held while anything it drives sat at
  its limit on the previous frame and the error pushes further into it
  (its own clip, the command it feeds, the surface or the throttle
  downstream), and reset while disengaged. The altitude's is also held
  while the throttle is at full in a climb or idle in a descent: the
  altitude error there is the motor's limit, not a trim. Each is tested
  in plain JSBSim, the fault first seen on the unguarded loop
  (tests/cli/native.rs: a saturating airspeed step and back, a roll
  reversal held at the 25 deg limit, a climb beyond the motor's power).

  Model-based trim scheduling (the seed: the Piccolo "relies on a
  mathematical model parameterized by the aircraft geometric data"): when
  the airspeed reference moves from the trim airspeed, the pitch and
  elevator trims move with it by the level-flight relations of this
  airframe, alpha(V) = (2 W / (rho V^2 S) - CL0) / CLalpha with
  2 W / (rho S) = 176.1 m^2/s^2 (10 kg, rho 1.202 at 200 m, S 0.9266) and
  elevator(V) = (Cm0 + Cmalpha alpha(V)) / -Cmde, i.e. -2.768 per rad of
  alpha. A model with other mass or aerodynamics needs these constants
  recomputed. The schedule stops at 13 m/s (1.08 times the 12 m/s stall
  speed), as an autopilot's minimum airspeed: below it only the altitude
  hold's feedback raises the nose, so a deceleration meets the stall at
  CLmax rather than being driven past it by the schedule.

  Bumpless engagement, inside the FCS: on the frame ap/engage goes from 0
  to 1 the autopilot samples its own trims (ap/trim/*: the elevator,
  throttle, pitch and indicated airspeed flying at that instant) and holds
  them until the next engagement. The four reference properties above are
  all a user sets, with gtt or in plain JSBSim: trim (or fly) with
  ap/engage = 0, write the references (the current altitude and airspeed
  for a bump-free start), then ap/engage = 1.

  Actuators (servo model): first-order lag of 30 rad/s bandwidth, rate
  limit 4 rad/s (230 deg/s: a loaded hobby-class digital servo's
  0.1-0.15 s per 60 deg), travel +-0.35 rad (20 deg) for ailerons and
  rudder, +-0.45 rad (26 deg) for the elevator (it must reach CLmax).
  The aerodynamic model
  is linear in the surfaces; the linear range of a real plain flap ends
  around 15 deg (0.26 rad), the threshold the validation tests use.
-->
<system name="piccolo_autopilot">

  <!-- References and switches. -->
  <property value="0"> ap/engage </property>
  <property value="0"> ap/bank-cmd-rad </property>
  <property value="18"> ap/airspeed-cmd-mps </property>
  <property value="200"> ap/altitude-cmd-m </property>
  <!-- Trim feed-forwards: sampled by the autopilot itself when it engages
       (channel Engagement); these are their values before the first
       engagement (18 m/s level flight), which only keep the disengaged
       schedule finite. -->
  <property value="0"> ap/trim/elevator-rad </property>
  <property value="0.371"> ap/trim/throttle-norm </property>
  <property value="0"> ap/trim/pitch-rad </property>
  <property value="18"> ap/trim/airspeed-mps </property>
  <property value="0"> ap/engaged-last </property>

  <!-- Gains (see aircraft/README.md for how they were chosen). -->
  <property value="0.436332"> ap/limit/bank-rad </property>
  <!-- The bank reference's shaping (channel Bank hold, ap/bank-ref-rad):
       30 deg/s, two stages of 0.15 s. gtt writes its adaptor's values here
       at the start (aircraft/antex_x02/gtt.toml [autopilot.bank_ref],
       which says why these); the same values stand here for a plain
       JSBSim user. -->
  <property value="0.523599"> ap/bank-ref/rate-limit-rps </property>
  <property value="0.15"> ap/bank-ref/tau-s </property>
  <property value="2.5"> ap/gain/bank-kp </property>
  <property value="0.30"> ap/gain/bank-ki </property>
  <property value="0.45"> ap/gain/roll-rate-kp </property>
  <property value="0.30"> ap/gain/yaw-rate-kp </property>
  <property value="0.2"> ap/gain/lateral-accel-kp </property>
  <property value="1.0"> ap/gain/lateral-accel-ki </property>
  <property value="0.025"> ap/gain/altitude-kp </property>
  <property value="0.003"> ap/gain/altitude-ki </property>
  <property value="0.05"> ap/gain/climb-rate-kd </property>
  <property value="1.2"> ap/gain/pitch-kp </property>
  <property value="0.6"> ap/gain/pitch-ki </property>
  <property value="0.12"> ap/gain/pitch-rate-kd </property>
  <property value="0.26"> ap/gain/turn-compensation </property>
  <property value="0.40"> ap/gain/airspeed-kp </property>
  <property value="0.05"> ap/gain/airspeed-ki </property>

  <channel name="Measurements">
    <fcs_function name="ap/not-engaged">
      <description>-1 while disengaged: holds the integrators at zero</description>
      <function>
        <difference>
          <property>ap/engage</property>
          <value> 1 </value>
        </difference>
      </function>
    </fcs_function>
    <fcs_function name="ap/altitude-m">
      <function>
        <product>
          <property>position/h-agl-ft</property>
          <value> 0.3048 </value>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="ap/climb-rate-mps">
      <function>
        <product>
          <property>velocities/h-dot-fps</property>
          <value> 0.3048 </value>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="ap/airspeed-mps">
      <function>
        <product>
          <property>velocities/vc-kts</property>
          <value> 0.514444 </value>
        </product>
      </function>
    </fcs_function>
  </channel>

  <channel name="Engagement">
    <!-- Sample-and-hold of the trims: each switch passes the current value
         through on the engage edge (ap/engage now on, ap/engaged-last, the
         previous frame's, off) and otherwise holds its own output. -->
    <switch name="ap/trim/elevator-rad">
      <default value="ap/trim/elevator-rad"/>
      <test logic="AND" value="fcs/elevator-pos-rad">
        ap/engage GE 0.5
        ap/engaged-last LT 0.5
      </test>
    </switch>
    <switch name="ap/trim/throttle-norm">
      <default value="ap/trim/throttle-norm"/>
      <test logic="AND" value="fcs/throttle-pos-norm">
        ap/engage GE 0.5
        ap/engaged-last LT 0.5
      </test>
    </switch>
    <switch name="ap/trim/pitch-rad">
      <default value="ap/trim/pitch-rad"/>
      <test logic="AND" value="attitude/theta-rad">
        ap/engage GE 0.5
        ap/engaged-last LT 0.5
      </test>
    </switch>
    <switch name="ap/trim/airspeed-mps">
      <default value="ap/trim/airspeed-mps"/>
      <test logic="AND" value="ap/airspeed-mps">
        ap/engage GE 0.5
        ap/engaged-last LT 0.5
      </test>
    </switch>
  </channel>

  <channel name="References">
    <actuator name="ap/airspeed-ref-mps">
      <description>The airspeed reference, rate-limited to 1 m/s^2 as a
        Piccolo limits its commanded accelerations (initialised to the
        command by the trim)</description>
      <input>ap/airspeed-cmd-mps</input>
      <rate_limit> 1.0 </rate_limit>
    </actuator>
    <fcs_function name="ap/alpha-schedule-delta-rad">
      <description>Level-flight alpha at the airspeed reference minus at the trim airspeed</description>
      <function>
        <product>
          <value> 38.28 </value> <!-- 176.1 / 4.6 (CLalpha) -->
          <difference>
            <quotient> <value> 1 </value> <product> <max> <property>ap/airspeed-ref-mps</property> <value> 13 </value> </max> <max> <property>ap/airspeed-ref-mps</property> <value> 13 </value> </max> </product> </quotient>
            <quotient> <value> 1 </value> <product> <property>ap/trim/airspeed-mps</property> <property>ap/trim/airspeed-mps</property> </product> </quotient>
          </difference>
        </product>
      </function>
    </fcs_function>
  </channel>

  <channel name="Bank hold">
    <fcs_function name="ap/bank-cmd-limited-rad">
      <function>
        <min>
          <property>ap/limit/bank-rad</property>
          <max>
            <product>
              <value> -1 </value>
              <property>ap/limit/bank-rad</property>
            </product>
            <property>ap/bank-cmd-rad</property>
          </max>
        </min>
      </function>
    </fcs_function>
    <fcs_function name="ap/bank-ref-filter-step-rad">
      <description>The bank reference is shaped, as a Piccolo's onboard
        computer shapes each new command it takes from the ground, by two
        equal first-order stages (each ap/bank-ref/tau-s, exact per frame:
        1 - exp(-dt / tau) of the way), the first rate-limited to
        ap/bank-ref/rate-limit-rps. A 1 Hz command arrives as a step, and
        unshaped each step reached the aileron at the servo's full rate
        (13-14 deg on the paper flight, against the 15 deg linear range).
        Two stages, not one, so that the reference's rate, fed forward
        below, is continuous: a single stage's rate jumps at each new
        command and would put the step back into the aileron. This is
        the first stage's step this frame (none while disengaged).</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> 0 </value>
          <min>
            <product> <property>ap/bank-ref/rate-limit-rps</property> <property>simulation/dt</property> </product>
            <max>
              <product> <value> -1 </value> <property>ap/bank-ref/rate-limit-rps</property> <property>simulation/dt</property> </product>
              <product>
                <difference>
                  <value> 1 </value>
                  <exp>
                    <quotient>
                      <product> <value> -1 </value> <property>simulation/dt</property> </product>
                      <max> <property>ap/bank-ref/tau-s</property> <value> 1e-6 </value> </max>
                    </quotient>
                  </exp>
                </difference>
                <difference>
                  <property>ap/bank-cmd-limited-rad</property>
                  <property>ap/bank-ref-filter-rad</property>
                </difference>
              </product>
            </max>
          </min>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="ap/bank-ref-filter-rad">
      <description>The first stage: its own last value (its state) plus
        this frame's step; while disengaged the limited command itself, so
        that it engages from where the command is.</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <property>ap/bank-cmd-limited-rad</property>
          <sum>
            <property>ap/bank-ref-filter-rad</property>
            <property>ap/bank-ref-filter-step-rad</property>
          </sum>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="ap/bank-ref-step-rad">
      <description>The second stage's step this frame.</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> 0 </value>
          <product>
                <difference>
                  <value> 1 </value>
                  <exp>
                    <quotient>
                      <product> <value> -1 </value> <property>simulation/dt</property> </product>
                      <max> <property>ap/bank-ref/tau-s</property> <value> 1e-6 </value> </max>
                    </quotient>
                  </exp>
                </difference>
                <difference>
                  <property>ap/bank-ref-filter-rad</property>
                  <property>ap/bank-ref-rad</property>
                </difference>
              </product>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="ap/bank-ref-rad">
      <description>The shaped bank reference the loop flies: the second
        stage's state plus its step; while disengaged the limited
        command.</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <property>ap/bank-cmd-limited-rad</property>
          <sum>
            <property>ap/bank-ref-rad</property>
            <property>ap/bank-ref-step-rad</property>
          </sum>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="ap/roll-rate-ref-rps">
      <description>The shaped reference's own rate, fed forward into the
        roll-rate command: without it the bank PI lagged a reference
        moving at a few deg/s, its integrator learned the lag as if it
        were a trim, and where the reference stopped at the 25 deg limit
        carried the bank a degree past it (26.0 deg in a roll-in ramped
        at 2.5 deg/s, target_at_ground_speed).</description>
      <function>
        <quotient>
          <property>ap/bank-ref-step-rad</property>
          <max> <property>simulation/dt</property> <value> 1e-6 </value> </max>
        </quotient>
      </function>
    </fcs_function>
    <summer name="ap/bank-error-rad">
      <input>ap/bank-ref-rad</input>
      <input>-attitude/phi-rad</input>
    </summer>
    <fcs_function name="ap/aileron-turn-rad">
      <description>The aileron a steady coordinated turn needs, fed forward:
        the yaw rate of the turn, g sin(phi) / V, rolls the aircraft into
        it (Clr 0.25: the outer wing is faster), and Clda 0.17 holds it,
        -(Clr / Clda) b / (2 V) r = -1.47 b / (2 V) r (-1.3 deg at 25 deg
        and 18 m/s). Without it the bank PI's integrator had to carry this
        trim, and moving it from one turn to the other in a reversal left
        the bank 3-7 deg past its reference for seconds.</description>
      <function>
        <product>
          <value> -1.4706 </value>
          <property>aero/bi2vel</property>
          <property>ap/yaw-rate-ref-rps</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="ap/bank-windup">
      <description>The bank PI's anti-windup (the pid's trigger: non-zero
        holds the integrator, negative resets it): -1 while disengaged; 1
        while the roll-rate command (+-1 rad/s) or the aileron (+-20 deg
        travel) sat at its limit last frame and the bank error pushes it
        further, since the integral then grows without moving the aircraft
        and unwinds afterwards as an overshoot; and 1 outside a 3 deg band
        of the reference, since away from it the bank is being rolled to,
        not trimmed (the integrator is there for the small steady residual
        the turn feed-forward leaves, a few hundredths of a rad/s).</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <product> <property>ap/bank-error-rad</property> <property>ap/roll-rate-cmd-rps</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/roll-rate-cmd-rps</property> </abs> <value> 0.999 </value> </ge>
              </and>
              <and>
                <gt> <product> <property>ap/bank-error-rad</property> <property>ap/aileron-unlimited-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/aileron-unlimited-rad</property> </abs> <value> 0.35 </value> </ge>
              </and>
              <gt> <abs> <property>ap/bank-error-rad</property> </abs> <value> 0.0524 </value> </gt>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="ap/roll-rate-turn-rps">
      <description>The body roll rate of a steady coordinated turn,
        p = -psi_dot sin(theta) with psi_dot = g tan(phi) / V (-0.016 rad/s
        at 25 deg, 18 m/s and the 3.7 deg cruise pitch): the kinematics of
        a level turn, fed forward with the turn's aileron so that neither
        is left to the integrator to build and, in a reversal, to unwind
        from one side to the other.</description>
      <function>
        <quotient>
          <product>
            <value> -32.174 </value>
            <tan><property>attitude/phi-rad</property></tan>
            <sin><property>attitude/theta-rad</property></sin>
          </product>
          <max>
            <property>velocities/vt-fps</property>
            <value> 20 </value>
          </max>
        </quotient>
      </function>
    </fcs_function>
    <pid name="ap/roll-rate-from-bank-rps">
      <input>ap/bank-error-rad</input>
      <kp>ap/gain/bank-kp</kp>
      <ki>ap/gain/bank-ki</ki>
      <trigger>ap/bank-windup</trigger>
    </pid>
    <summer name="ap/roll-rate-cmd-rps">
      <input>ap/roll-rate-from-bank-rps</input>
      <input>ap/roll-rate-turn-rps</input>
      <input>ap/roll-rate-ref-rps</input>
      <clipto> <min> -1.0 </min> <max> 1.0 </max> </clipto>
    </summer>
    <summer name="ap/roll-rate-error-rps">
      <input>ap/roll-rate-cmd-rps</input>
      <input>-velocities/p-rad_sec</input>
    </summer>
    <pure_gain name="ap/aileron-from-rate-rad">
      <input>ap/roll-rate-error-rps</input>
      <gain>ap/gain/roll-rate-kp</gain>
    </pure_gain>
    <summer name="ap/aileron-unlimited-rad">
      <input>ap/aileron-from-rate-rad</input>
      <input>ap/aileron-turn-rad</input>
    </summer>
    <pure_gain name="ap/aileron-rad">
      <input>ap/aileron-unlimited-rad</input>
      <gain>1</gain>
      <clipto> <min> -0.35 </min> <max> 0.35 </max> </clipto>
    </pure_gain>
  </channel>

  <channel name="Yaw damper and turn coordinator">
    <fcs_function name="ap/yaw-rate-ref-rps">
      <description>Coordinated-turn body yaw rate g sin(phi) / V</description>
      <function>
        <quotient>
          <product>
            <value> 32.174 </value>
            <sin><property>attitude/phi-rad</property></sin>
          </product>
          <max>
            <property>velocities/vt-fps</property>
            <value> 20 </value>
          </max>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="ap/rudder-windup">
      <description>The ball-centring PI's anti-windup: -1 while disengaged;
        1 while its own output (+-0.2 rad, the share of the rudder it may
        take) or the rudder (+-20 deg travel) sat at its limit last frame
        and the side force pushes it further.</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <product> <property>accelerations/Ny</property> <property>ap/rudder-from-ny-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/rudder-from-ny-rad</property> </abs> <value> 0.1999 </value> </ge>
              </and>
              <and>
                <gt> <product> <property>accelerations/Ny</property> <property>ap/rudder-unlimited-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/rudder-unlimited-rad</property> </abs> <value> 0.35 </value> </ge>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="ap/rudder-from-ny-rad">
      <description>Ball centring: PI on the lateral load factor. A side
        force to the left (Ny &lt; 0) means the nose is left of the turn:
        rudder + yaws left, so the demand enters with the sign of Ny.</description>
      <input>accelerations/Ny</input>
      <kp>ap/gain/lateral-accel-kp</kp>
      <ki>ap/gain/lateral-accel-ki</ki>
      <trigger>ap/rudder-windup</trigger>
      <clipto> <min> -0.2 </min> <max> 0.2 </max> </clipto>
    </pid>
    <fcs_function name="ap/rudder-unlimited-rad">
      <description>Rudder: yaw damper on the yaw-rate error (Cndr &lt; 0, so + rudder yaws left) plus ball centring</description>
      <function>
        <sum>
          <product>
            <property>ap/gain/yaw-rate-kp</property>
            <difference>
              <property>velocities/r-rad_sec</property>
              <property>ap/yaw-rate-ref-rps</property>
            </difference>
          </product>
          <property>ap/rudder-from-ny-rad</property>
        </sum>
      </function>
    </fcs_function>
    <pure_gain name="ap/rudder-rad">
      <input>ap/rudder-unlimited-rad</input>
      <gain>1</gain>
      <clipto> <min> -0.35 </min> <max> 0.35 </max> </clipto>
    </pure_gain>
  </channel>

  <channel name="Altitude hold">
    <summer name="ap/altitude-error-m">
      <input>ap/altitude-cmd-m</input>
      <input>-ap/altitude-m</input>
    </summer>
    <fcs_function name="ap/altitude-windup">
      <description>The altitude PI's anti-windup: -1 while disengaged; 1
        while anything between it and the aircraft's energy sat at a limit
        last frame in the direction the altitude error pushes: its own
        output (+-0.2 rad), the pitch command (+-15 deg), the elevator
        (+-26 deg; nose up is elevator -), or the throttle (full in a climb,
        idle in a descent: past these the motor cannot give the energy the
        altitude needs, so the error is the power's limit, not a trim the
        integrator should learn; integrated, a 60 m climb at 24 m/s wound
        it so far that the aircraft overshot by 45 m).</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <product> <property>ap/altitude-error-m</property> <property>ap/pitch-from-altitude-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/pitch-from-altitude-rad</property> </abs> <value> 0.1999 </value> </ge>
              </and>
              <and>
                <gt> <product> <property>ap/altitude-error-m</property> <property>ap/pitch-cmd-unlimited-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/pitch-cmd-unlimited-rad</property> </abs> <value> 0.26 </value> </ge>
              </and>
              <and>
                <lt> <product> <property>ap/altitude-error-m</property> <property>ap/elevator-unlimited-rad</property> </product> <value> 0 </value> </lt>
                <ge> <abs> <property>ap/elevator-unlimited-rad</property> </abs> <value> 0.45 </value> </ge>
              </and>
              <and>
                <gt> <property>ap/altitude-error-m</property> <value> 0 </value> </gt>
                <ge> <property>ap/throttle-unlimited</property> <value> 1 </value> </ge>
              </and>
              <and>
                <lt> <property>ap/altitude-error-m</property> <value> 0 </value> </lt>
                <le> <property>ap/throttle-unlimited</property> <value> 0 </value> </le>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="ap/pitch-from-altitude-rad">
      <input>ap/altitude-error-m</input>
      <kp>ap/gain/altitude-kp</kp>
      <ki>ap/gain/altitude-ki</ki>
      <trigger>ap/altitude-windup</trigger>
      <clipto> <min> -0.2 </min> <max> 0.2 </max> </clipto>
    </pid>
    <fcs_function name="ap/pitch-cmd-unlimited-rad">
      <function>
        <sum>
          <property>ap/trim/pitch-rad</property>
          <property>ap/alpha-schedule-delta-rad</property>
          <property>ap/pitch-from-altitude-rad</property>
          <product>
            <value> -1 </value>
            <property>ap/gain/climb-rate-kd</property>
            <property>ap/climb-rate-mps</property>
          </product>
        </sum>
      </function>
    </fcs_function>
    <pure_gain name="ap/pitch-cmd-rad">
      <input>ap/pitch-cmd-unlimited-rad</input>
      <gain>1</gain>
      <clipto> <min> -0.26 </min> <max> 0.26 </max> </clipto>
    </pure_gain>
    <summer name="ap/pitch-error-rad">
      <input>ap/pitch-cmd-rad</input>
      <input>-attitude/theta-rad</input>
    </summer>
    <fcs_function name="ap/pitch-windup">
      <description>The pitch PI's anti-windup: -1 while disengaged; 1 while
        its own output or the elevator (both +-26 deg, the travel; nose up
        is elevator -) sat at its limit last frame in the direction the
        pitch error pushes.</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <product> <property>ap/pitch-error-rad</property> <property>ap/elevator-from-pitch-rad</property> </product> <value> 0 </value> </gt>
                <ge> <abs> <property>ap/elevator-from-pitch-rad</property> </abs> <value> 0.4499 </value> </ge>
              </and>
              <and>
                <lt> <product> <property>ap/pitch-error-rad</property> <property>ap/elevator-unlimited-rad</property> </product> <value> 0 </value> </lt>
                <ge> <abs> <property>ap/elevator-unlimited-rad</property> </abs> <value> 0.45 </value> </ge>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="ap/elevator-from-pitch-rad">
      <input>ap/pitch-error-rad</input>
      <kp>ap/gain/pitch-kp</kp>
      <ki>ap/gain/pitch-ki</ki>
      <trigger>ap/pitch-windup</trigger>
      <clipto> <min> -0.45 </min> <max> 0.45 </max> </clipto>
    </pid>
    <fcs_function name="ap/elevator-unlimited-rad">
      <description>Elevator: + is nose down, so pitch-up demand enters negative</description>
      <function>
        <sum>
          <property>ap/trim/elevator-rad</property>
          <product>
            <value> -2.768 </value>
            <property>ap/alpha-schedule-delta-rad</property>
          </product>
          <product>
            <value> -1 </value>
            <property>ap/elevator-from-pitch-rad</property>
          </product>
          <product>
            <property>ap/gain/pitch-rate-kd</property>
            <property>velocities/q-rad_sec</property>
          </product>
          <product>
            <value> -1 </value>
            <property>ap/gain/turn-compensation</property>
            <difference>
              <quotient>
                <value> 1 </value>
                <max>
                  <cos><property>attitude/phi-rad</property></cos>
                  <value> 0.5 </value>
                </max>
              </quotient>
              <value> 1 </value>
            </difference>
          </product>
        </sum>
      </function>
    </fcs_function>
    <pure_gain name="ap/elevator-rad">
      <input>ap/elevator-unlimited-rad</input>
      <gain>1</gain>
      <clipto> <min> -0.45 </min> <max> 0.45 </max> </clipto>
    </pure_gain>
  </channel>

  <channel name="Airspeed hold">
    <summer name="ap/airspeed-error-mps">
      <input>ap/airspeed-ref-mps</input>
      <input>-ap/airspeed-mps</input>
    </summer>
    <fcs_function name="ap/throttle-windup">
      <description>The airspeed PI's anti-windup: -1 while disengaged; 1 while
        the autopilot's own throttle demand (trim + feed-forward + PI,
        before its 0-1 clip) sat at a limit last frame and the error pushes
        it further. Not fcs/throttle-pos-norm: JSBSim sets that from the
        manual throttle command at the start of every frame, before the
        mode switch writes this loop's value, so a test on it saw the
        manual 0.36 and never held the integrator (a 30 m/s command wound
        it from 0.6 to 9.2 in 55 s, and back at 18 m/s the throttle stayed
        full 17 s more).</description>
      <function>
        <ifthen>
          <lt> <property>ap/engage</property> <value> 0.5 </value> </lt>
          <value> -1 </value>
          <ifthen>
            <or>
              <and>
                <gt> <property>ap/airspeed-error-mps</property> <value> 0 </value> </gt>
                <ge> <property>ap/throttle-unlimited</property> <value> 1 </value> </ge>
              </and>
              <and>
                <lt> <property>ap/airspeed-error-mps</property> <value> 0 </value> </lt>
                <le> <property>ap/throttle-unlimited</property> <value> 0 </value> </le>
              </and>
            </or>
            <value> 1 </value>
            <value> 0 </value>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <pid name="ap/throttle-pi">
      <input>ap/airspeed-error-mps</input>
      <kp>ap/gain/airspeed-kp</kp>
      <ki>ap/gain/airspeed-ki</ki>
      <trigger>ap/throttle-windup</trigger>
    </pid>
    <fcs_function name="ap/throttle-feedforward">
      <description>Level-flight throttle change from the trim airspeed to the commanded one</description>
      <function>
        <difference>
          <sum>
            <product> <value> -0.0990 </value> <property>ap/airspeed-ref-mps</property> </product>
            <product> <value> 0.003706 </value> <property>ap/airspeed-ref-mps</property> <property>ap/airspeed-ref-mps</property> </product>
          </sum>
          <sum>
            <product> <value> -0.0990 </value> <property>ap/trim/airspeed-mps</property> </product>
            <product> <value> 0.003706 </value> <property>ap/trim/airspeed-mps</property> <property>ap/trim/airspeed-mps</property> </product>
          </sum>
        </difference>
      </function>
    </fcs_function>
    <summer name="ap/throttle-unlimited">
      <input>ap/trim/throttle-norm</input>
      <input>ap/throttle-feedforward</input>
      <input>ap/throttle-pi</input>
    </summer>
    <pure_gain name="ap/throttle-norm">
      <input>ap/throttle-unlimited</input>
      <gain>1</gain>
      <clipto> <min> 0 </min> <max> 1 </max> </clipto>
    </pure_gain>
  </channel>

  <channel name="Mode switch and actuators">
    <!-- Manual (disengaged) path: normalised command plus trim, scaled to
         travel. JSBSim's trim adjusts the pitch-trim, aileron and rudder
         commands and the throttle. -->
    <summer name="ap/manual-aileron-norm">
      <input>fcs/aileron-cmd-norm</input>
      <input>fcs/roll-trim-cmd-norm</input>
    </summer>
    <pure_gain name="ap/manual-aileron-rad">
      <input>ap/manual-aileron-norm</input>
      <gain>0.35</gain>
    </pure_gain>
    <summer name="ap/manual-elevator-norm">
      <input>fcs/elevator-cmd-norm</input>
      <input>fcs/pitch-trim-cmd-norm</input>
    </summer>
    <pure_gain name="ap/manual-elevator-rad">
      <input>ap/manual-elevator-norm</input>
      <gain>0.45</gain>
    </pure_gain>
    <summer name="ap/manual-rudder-norm">
      <input>fcs/rudder-cmd-norm</input>
      <input>fcs/yaw-trim-cmd-norm</input>
    </summer>
    <pure_gain name="ap/manual-rudder-rad">
      <input>ap/manual-rudder-norm</input>
      <gain>0.35</gain>
    </pure_gain>
    <switch name="ap/aileron-demand-rad">
      <default value="ap/manual-aileron-rad"/>
      <test value="ap/aileron-rad"> ap/engage GE 0.5 </test>
    </switch>
    <switch name="ap/elevator-demand-rad">
      <default value="ap/manual-elevator-rad"/>
      <test value="ap/elevator-rad"> ap/engage GE 0.5 </test>
    </switch>
    <switch name="ap/rudder-demand-rad">
      <default value="ap/manual-rudder-rad"/>
      <test value="ap/rudder-rad"> ap/engage GE 0.5 </test>
    </switch>
    <switch name="ap/throttle-demand-norm">
      <default value="fcs/throttle-cmd-norm"/>
      <test value="ap/throttle-norm"> ap/engage GE 0.5 </test>
      <output>fcs/throttle-pos-norm</output>
    </switch>
    <actuator name="ap/aileron-actuator">
      <input>ap/aileron-demand-rad</input>
      <lag> 30 </lag>
      <rate_limit> 4.0 </rate_limit>
      <clipto> <min> -0.35 </min> <max> 0.35 </max> </clipto>
      <output>fcs/left-aileron-pos-rad</output>
    </actuator>
    <pure_gain name="ap/right-aileron">
      <input>fcs/left-aileron-pos-rad</input>
      <gain>-1</gain>
      <output>fcs/right-aileron-pos-rad</output>
    </pure_gain>
    <actuator name="ap/elevator-actuator">
      <input>ap/elevator-demand-rad</input>
      <lag> 30 </lag>
      <rate_limit> 4.0 </rate_limit>
      <clipto> <min> -0.45 </min> <max> 0.45 </max> </clipto>
      <output>fcs/elevator-pos-rad</output>
    </actuator>
    <actuator name="ap/rudder-actuator">
      <input>ap/rudder-demand-rad</input>
      <lag> 30 </lag>
      <rate_limit> 4.0 </rate_limit>
      <clipto> <min> -0.35 </min> <max> 0.35 </max> </clipto>
      <output>fcs/rudder-pos-rad</output>
    </actuator>
  </channel>
  <channel name="Engagement memory">
    <!-- ap/engage as this frame leaves it, for the next frame's edge test
         (the last component, so the Engagement channel reads the previous
         frame's value). -->
    <pure_gain name="ap/engaged-last">
      <input>ap/engage</input>
      <gain>1</gain>
    </pure_gain>
  </channel>

</system>
