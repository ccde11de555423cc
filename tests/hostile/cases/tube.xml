<?xml version="1.0"?>
<!-- The XML twin of tube.ini (base deck of the hostile corpus). -->
<cspm>
  <simulation>
    <dimension>1</dimension>
    <t_end>0.01</t_end>
    <dt>0.0005</dt>
    <h_factor>1.3</h_factor>
  </simulation>
  <scene>
    <type>shock_tube</type>
    <edges>-0.6 0 0.6</edges>
    <rho>1 0.25</rho>
    <p>1 0.1795</p>
    <particles>80 20</particles>
    <equal_mass>true</equal_mass>
    <centred>true</centred>
  </scene>
  <integrator><type>ssp_rk3</type></integrator>
  <stabilizers><list>artificial_viscosity</list></stabilizers>
</cspm>
