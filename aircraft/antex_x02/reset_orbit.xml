<?xml version="1.0"?>
<!-- Initial conditions of jsbsim_orbit.xml: 18 m/s indicated (34.99 kt)
     at 200 m above the ground, heading north, over the seed's airfield
     (Sintra); engines running. -->
<initialize name="reset_orbit">
  <latitude unit="DEG" type="geodetic"> 38.8306 </latitude>
  <longitude unit="DEG"> -9.3394 </longitude>
  <altitudeAGL unit="M"> 200.0 </altitudeAGL>
  <vc unit="KTS"> 34.989 </vc>
  <psi unit="DEG"> 0.0 </psi>
  <running> -1 </running>
</initialize>
