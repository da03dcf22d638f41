<?xml version="1.0"?>
<!--
  antex_motor: the ANTEX-like UAV's electric motor, defined by the gtt
  project. JSBSim's electric engine delivers throttle x rated power to the
  propeller shaft.

  Rated shaft power 680 W: the power the 16 in antex_prop absorbs at
  27.8 m/s level flight (the seed's 100 km/h maximum), where the drag of the
  X02 model is 20.1 N (aircraft/README.md, "Sizing"). Measured at full
  throttle: 27.34 m/s level (gtt aircraft check antex_x02).

  Why not more. Real aircraft keep 30-50 % of speed margin over their
  cruise, and this one has 52 %: 27.34 m/s against the seed's 18 m/s
  cruise. The seed's Table 1 gives the X02's maximum speed, 100 km/h, as
  the aircraft's own figure; a larger motor would make the model faster
  than the aircraft it stands for, and the margin the tracking law needs
  is in bank, not in speed (it flies at constant airspeed).
-->
<electric_engine name="antex_motor">
  <power unit="WATTS"> 680.0 </power>
</electric_engine>
