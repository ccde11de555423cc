<?xml version="1.0"?>
<!-- The paper's 1D shock tube, the XML twin of shock_tube_1d.ini: the same tree, the same run
     (its final.csv is byte-identical). Sections are elements under <cspm>, keys their children. -->
<cspm>
  <simulation>
    <dimension>1</dimension>
    <t_end>0.2</t_end>
    <dt>0.0005</dt>
    <h_factor>1.3</h_factor>
  </simulation>
  <scene>
    <type>shock_tube</type>
    <edges>-0.6 0 0.6</edges>
    <rho>1 0.25</rho>
    <p>1 0.1795</p>
    <v>0 0</v>
    <particles>320 80</particles>
    <equal_mass>true</equal_mass>
    <centred>true</centred>
  </scene>
  <kernel><type>cubic_spline</type></kernel>
  <neighbours><type>cell_list</type></neighbours>
  <approximation><type>cspm</type></approximation>
  <eos>
    <type>ideal_gas</type>
    <gamma>1.4</gamma>
  </eos>
  <integrator><type>ssp_rk3</type></integrator>
  <stabilizers><list>initial_smoothing artificial_viscosity</list></stabilizers>
  <stabilizer.initial_smoothing><width>0.5</width></stabilizer.initial_smoothing>
  <stabilizer.artificial_viscosity>
    <alpha>1</alpha>
    <beta>1</beta>
  </stabilizer.artificial_viscosity>
  <verify><window>-0.35 0.35</window></verify>
  <output><times>0.05 0.1 0.15</times></output>
</cspm>
