<?xml version="1.0"?>
<!--
  antex_prop: the ANTEX-like UAV's fixed-pitch propeller, defined by the gtt
  project.

  Diameter 16 in (0.406 m), 2 blades: sized so that the 680 W motor drives
  the X02 to 27.8 m/s (the seed's 100 km/h maximum) at full throttle and
  holds 18 m/s level at about 36 % throttle (aircraft/README.md).

  C_THRUST and C_POWER are the published quadratic fits of the Aerosonde's
  propeller coefficients (Beard & McLain, "Small Unmanned Aircraft", mavsim
  parameters: CT(J) = 0.09357 - 0.06044 J - 0.1079 J^2,
  CQ(J) = 0.005230 + 0.004970 J - 0.01664 J^2, C_POWER = 2 pi CQ),
  tabulated here every 0.05 in J. C_POWER is floored at 0.0005 where the fit
  would go negative (windmilling is not modelled).

  Inertia: 2.5e-3 kg m^2, an effective value 2.8 times the physical one.
  The physical rotating mass is a 60 g two-blade 16 in propeller,
  (1/12) m D^2 = 8.2e-4 kg m^2, plus an outrunner bell of about 80 g at
  25 mm, 0.5e-4 kg m^2: 9.0e-4 kg m^2. But JSBSim's trim marches the
  engines to steady state with 0.5 s time steps (FGPropulsion's
  GetSteadyState), and that explicit iteration diverges when the
  propeller's spin-up time constant, tau = Ixx w^2 / (4.46 P) for this
  fit, is under 0.25 s, which the physical value gives at full power
  (tau = 0.21 s), so every trim failed. 2.5e-3 keeps tau >= 0.6 s across
  the envelope. Cost: thrust follows the throttle with a 0.6-1 s lag
  instead of ~0.25 s; the airspeed hold (time constant ~3 s) tolerates it.
-->
<propeller name="antex_prop">
  <ixx unit="KG*M2"> 2.5e-3 </ixx>
  <diameter unit="IN"> 16 </diameter>
  <numblades> 2 </numblades>
  <constspeed> 0 </constspeed>
  <table name="C_THRUST" type="internal">
    <tableData>
        0.00   0.09357
        0.05   0.09028
        0.10   0.08645
        0.15   0.08208
        0.20   0.07717
        0.25   0.07172
        0.30   0.06573
        0.35   0.05920
        0.40   0.05213
        0.45   0.04452
        0.50   0.03638
        0.55   0.02769
        0.60   0.01846
        0.65   0.00870
        0.70  -0.00161
        0.75  -0.01245
        0.80  -0.02384
        0.85  -0.03576
        0.90  -0.04823
        0.95  -0.06123
        1.00  -0.07477
    </tableData>
  </table>
  <table name="C_POWER" type="internal">
    <tableData>
        0.00   0.03286
        0.05   0.03416
        0.10   0.03494
        0.15   0.03519
        0.20   0.03492
        0.25   0.03413
        0.30   0.03282
        0.35   0.03098
        0.40   0.02862
        0.45   0.02574
        0.50   0.02234
        0.55   0.01841
        0.60   0.01396
        0.65   0.00899
        0.70   0.00349
        0.75   0.00050
        0.80   0.00050
        0.85   0.00050
        0.90   0.00050
        0.95   0.00050
        1.00   0.00050
    </tableData>
  </table>
</propeller>
