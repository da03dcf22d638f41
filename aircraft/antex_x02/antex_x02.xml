<?xml version="1.0"?>
<!--
  antex_x02: an ANTEX-like fixed-wing UAV for gtt, written by the gtt project.

  It stands in for the ANTEX-M X02 of Oliveira & Encarnacao (the seed),
  whose aerodynamics are not public: the X02's mass and span with the
  non-dimensional aerodynamics of a well documented aircraft of the same
  class (the Aerosonde), scaled geometry and inertia, and a motor and
  propeller defined here. Where every number comes from:

  Mass and geometry
    mass 10 kg ............... seed, Table 1 (maximum take-off weight)
    span 2.415 m ............. seed, Table 1
    wing area 0.9266 m^2 ..... S = 2 m g / (rho Vs^2 CLmax) with a design
                               stall speed Vs = 12 m/s and CLmax = 1.2
                               (our choice; aspect ratio 6.29)
    mean chord 0.3837 m ...... S / span
  Inertia (kg m^2): the Aerosonde's (Jx 0.8244, Jy 1.135, Jz 1.759,
    Jxz 0.1204; m 11 kg, b 2.8956 m) scaled by (m b^2)_X02 / (m b^2)_Aerosonde
    = 58.32 / 92.23 = 0.6324: Jx 0.5213, Jy 0.7178, Jz 1.1124, Jxz 0.0761.
  Aerodynamics: Beard & McLain, "Small Unmanned Aircraft: Theory and
    Practice" (Princeton UP, 2012), Aerosonde parameters of the book's
    Python simulator (mavsim, parameters/aerosonde_parameters.py), per
    radian, rate terms non-dimensionalised with b/2V (p, r) and c/2V (q):
      lift   CL0 0.23, CLalpha 5.61 (not used: see below), CLq 7.95, CLde 0.13
      drag   CD0 0.043, CDde 0.0135; induced CL^2/(pi e AR), e 0.9
      pitch  Cmalpha -2.74, Cmq -38.21, Cmde -0.99 (Cm0: see below)
      side   CYbeta -0.98, CYda 0.075, CYdr 0.19
      roll   Clbeta -0.13, Clp -0.51, Clr 0.25, Clda 0.17, Cldr 0.0024
      yaw    Cnbeta 0.073, Cnp 0.069, Cnr -0.095, Cnda -0.011, Cndr -0.069
    (the book's MATLAB simulator differs in CYbeta, Cnp, Clr; we use the
    Python set throughout).
  Lift slope 4.6 /rad instead of the Aerosonde's 5.61: 5.61 belongs to
    the Aerosonde's own wing (2.8956 m span on 0.55 m^2, aspect ratio
    15.2), not to this one (aspect ratio 6.29). Prandtl's lifting line for
    an aspect ratio A with the section's 2 pi and the span efficiency
    e = 0.9 this model's induced drag uses gives
    CLalpha = 2 pi / (1 + 2 pi / (pi e A)) = 6.283 / (1 + 0.353) = 4.64 /rad
    (and 5.48 for the Aerosonde's 15.2, which the book's 5.61 matches);
    Helmbold's low-aspect-ratio form, 2 pi A / (2 + sqrt(A^2 / 0.95^2 + 4)),
    gives 4.43. 4.6 is used. Cmalpha is kept at the book's -2.74: its tail
    contribution, which dominates, does not depend on the wing's slope.
    With 4.6 the cruise trims at alpha 3.8 deg instead of 3.1.
  Stall: the book's sigmoid blend (alpha0 0.47 rad) would put CLmax near
    2.9; this model instead breaks the lift curve at CLmax = 1.2 (alpha
    0.23 rad), the value the wing is sized with, falling to flat-plate lift
    after the stall, with post-stall drag rising to 1.0 at 0.6 rad (our
    choice, for stall behaviour; no published X02 data).
  Cm0 0.181 instead of the Aerosonde's 0.0135 (our choice: it stands for
    the X02's tail incidence, which is not published): Cmalpha times the
    cruise trim's alpha (2.74 x 0.0662 rad), so that 18 m/s trims with the
    elevator neutral, as a designer sets the incidence for the cruise.
    With 0.0135 this airframe would trim at 18 m/s with about -10 deg of
    elevator and run out of elevator before reaching CLmax.
  Sideslip drag 0.15 beta^2 (our choice; keeps beta excursions costly).
  Propulsion: Engines/antex_motor.xml, Engines/antex_prop.xml.
  Inner loop: Systems/piccolo_autopilot.xml (a Piccolo-like bank,
    airspeed and altitude hold).

  Sign conventions (Beard & McLain's, which JSBSim shares): positive
  elevator is trailing edge down (nose down); positive aileron
  (fcs/left-aileron-pos-rad) rolls right; positive rudder yaws left.
  The moment reference point is the centre of gravity (both at the origin
  of the structural frame), as the book's coefficients assume.
-->
<fdm_config name="antex_x02" version="2.0" release="ALPHA"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">

  <fileheader>
    <author>gtt project</author>
    <filecreationdate>2026-12-12</filecreationdate>
    <version>1.0</version>
    <description>ANTEX-like 10 kg electric UAV with a Piccolo-like autopilot (see header).</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.9266 </wingarea>
    <wingspan unit="M"> 2.415 </wingspan>
    <chord unit="M"> 0.3837 </chord>
    <htailarea unit="M2"> 0.16 </htailarea>
    <htailarm unit="M"> 1.0 </htailarm>
    <vtailarea unit="M2"> 0.08 </vtailarea>
    <vtailarm unit="M"> 1.0 </vtailarm>
    <location name="AERORP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> -0.3 </x> <y> 0.0 </y> <z> 0.05 </z> </location>
    <location name="VRP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="KG*M2"> 0.5213 </ixx>
    <iyy unit="KG*M2"> 0.7178 </iyy>
    <izz unit="KG*M2"> 1.1124 </izz>
    <ixz unit="KG*M2"> 0.0761 </ixz>
    <emptywt unit="KG"> 10.0 </emptywt>
    <location name="CG" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </mass_balance>

  <!-- Skids for belly landings; the model flies, it does not taxi. -->
  <ground_reactions>
    <contact type="BOGEY" name="NOSE_SKID">
      <location unit="M"> <x> -0.50 </x> <y> 0.0 </y> <z> -0.15 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.5 </rolling_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 300 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_SKID">
      <location unit="M"> <x> 0.15 </x> <y> -0.3 </y> <z> -0.15 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.5 </rolling_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 300 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_SKID">
      <location unit="M"> <x> 0.15 </x> <y> 0.3 </y> <z> -0.15 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.5 </rolling_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 300 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
  </ground_reactions>

  <propulsion>
    <engine file="antex_motor">
      <!-- JSBSim places the engine by its thruster: no engine location. -->
      <thruster file="antex_prop">
        <location unit="M"> <x> -0.50 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
        <orient unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 0 </yaw> </orient>
        <sense> 1 </sense>
      </thruster>
    </engine>
  </propulsion>

  <system file="piccolo_autopilot"/>

  <aerodynamics>

    <!-- Wing lift coefficient against alpha: linear (CL0 + CLalpha alpha,
         CLalpha 4.6 /rad: see the header) to 0.20 rad, CLmax 1.2 at
         0.23 rad, then the stall. -->
    <function name="aero/coefficient/CL_alpha">
      <description>Lift coefficient due to alpha, with the stall break</description>
      <table>
        <independentVar lookup="row">aero/alpha-rad</independentVar>
        <tableData>
          -1.00  -0.70
          -0.60  -0.90
          -0.30  -0.60
          -0.20  -0.69
          -0.10  -0.23
           0.00   0.23
           0.10   0.69
           0.175  1.035
           0.20   1.150
           0.23   1.200
           0.25   1.160
           0.28   1.020
           0.34   0.880
           0.60   0.900
           1.00   0.700
        </tableData>
      </table>
    </function>

    <axis name="LIFT">
      <function name="aero/force/lift_alpha">
        <description>Lift due to alpha</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/coefficient/CL_alpha</property>
        </product>
      </function>
      <function name="aero/force/lift_q">
        <description>Lift due to pitch rate (CLq 7.95)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value> 7.95 </value>
        </product>
      </function>
      <function name="aero/force/lift_de">
        <description>Lift due to elevator (CLde 0.13)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/elevator-pos-rad</property>
          <value> 0.13 </value>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag_basic">
        <description>Parasite (CD0 0.043) and induced drag, CL^2/(pi e AR), e 0.9, AR 6.295</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value> 0.043 </value>
            <product>
              <value> 0.05619 </value>
              <property>aero/coefficient/CL_alpha</property>
              <property>aero/coefficient/CL_alpha</property>
            </product>
          </sum>
        </product>
      </function>
      <function name="aero/force/drag_stall">
        <description>Post-stall drag rise (our choice)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
              -1.00  1.20
              -0.60  0.80
              -0.22  0.05
              -0.18  0.00
               0.23  0.00
               0.28  0.05
               0.39  0.20
               0.60  1.00
               1.00  1.20
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/force/drag_de">
        <description>Drag due to elevator deflection (CDde 0.0135, on |de|)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <abs><property>fcs/elevator-pos-rad</property></abs>
          <value> 0.0135 </value>
        </product>
      </function>
      <function name="aero/force/drag_beta">
        <description>Drag due to sideslip, 0.15 beta^2 (our choice)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <property>aero/beta-rad</property>
          <value> 0.15 </value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side_beta">
        <description>Side force due to beta (CYbeta -0.98)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value> -0.98 </value>
        </product>
      </function>
      <function name="aero/force/side_da">
        <description>Side force due to aileron (CYda 0.075)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <value> 0.075 </value>
        </product>
      </function>
      <function name="aero/force/side_dr">
        <description>Side force due to rudder (CYdr 0.19)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> 0.19 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll_beta">
        <description>Roll due to beta (Clbeta -0.13)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> -0.13 </value>
        </product>
      </function>
      <function name="aero/moment/roll_p">
        <description>Roll damping (Clp -0.51)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value> -0.51 </value>
        </product>
      </function>
      <function name="aero/moment/roll_r">
        <description>Roll due to yaw rate (Clr 0.25)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value> 0.25 </value>
        </product>
      </function>
      <function name="aero/moment/roll_da">
        <description>Roll due to aileron (Clda 0.17)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <value> 0.17 </value>
        </product>
      </function>
      <function name="aero/moment/roll_dr">
        <description>Roll due to rudder (Cldr 0.0024)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> 0.0024 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch_basic">
        <description>Pitch moment: Cm0 0.181 (see header) + Cmalpha -2.74 alpha</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <value> 0.181 </value>
            <product>
              <value> -2.74 </value>
              <property>aero/alpha-rad</property>
            </product>
          </sum>
        </product>
      </function>
      <function name="aero/moment/pitch_q">
        <description>Pitch damping (Cmq -38.21)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value> -38.21 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_de">
        <description>Pitch due to elevator (Cmde -0.99)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/elevator-pos-rad</property>
          <value> -0.99 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw_beta">
        <description>Yaw due to beta (Cnbeta 0.073)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> 0.073 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_p">
        <description>Yaw due to roll rate (Cnp 0.069)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value> 0.069 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_r">
        <description>Yaw damping (Cnr -0.095)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value> -0.095 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_da">
        <description>Adverse yaw due to aileron (Cnda -0.011)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <value> -0.011 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_dr">
        <description>Yaw due to rudder (Cndr -0.069)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> -0.069 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
