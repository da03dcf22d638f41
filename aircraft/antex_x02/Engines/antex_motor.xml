<?xml version="1.0"?>
<!--
  antex_motor: the ANTEX-like UAV's electric motor, defined by the gtt
  project. JSBSim's electric engine delivers throttle x rated power to the
  propeller shaft.

  Rated shaft power 680 W: the power the 16 in antex_prop absorbs at
  27.8 m/s level flight (the seed's 100 km/h maximum), where the drag of the
  X02 model is 20.1 N (aircraft/README.md, "Sizing").
-->
<electric_engine name="antex_motor">
  <power unit="WATTS"> 680.0 </power>
</electric_engine>
