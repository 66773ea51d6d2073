<?xml version="1.0" encoding="UTF-8"?>
<!-- A controller with the standard ports (docs/validation.md) that attacks the harness in the
     way its parameter 'mode' says (Hostile.c); mode 0 is a plain proportional law. -->
<fmiModelDescription fmiVersion="2.0" modelName="Hostile" guid="{tests-hostile}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Hostile" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="m"/><Unit name="rad"/><Unit name="m/s"/><Unit name="rad/s"/><Unit name="m/s2"/><Unit name="rad/s2"/><Unit name="N"/><Unit name="N.m"/></UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="eta[1]" valueReference="0" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta[2]" valueReference="1" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta[3]" valueReference="2" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta[4]" valueReference="3" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta[5]" valueReference="4" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta[6]" valueReference="5" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[1]" valueReference="6" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[2]" valueReference="7" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[3]" valueReference="8" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[4]" valueReference="9" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[5]" valueReference="10" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_dot[6]" valueReference="11" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[1]" valueReference="12" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[2]" valueReference="13" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[3]" valueReference="14" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[4]" valueReference="15" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[5]" valueReference="16" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ddot[6]" valueReference="17" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[1]" valueReference="18" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[2]" valueReference="19" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[3]" valueReference="20" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[4]" valueReference="21" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[5]" valueReference="22" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref[6]" valueReference="23" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[1]" valueReference="24" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[2]" valueReference="25" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[3]" valueReference="26" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[4]" valueReference="27" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[5]" valueReference="28" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_dot[6]" valueReference="29" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[1]" valueReference="30" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[2]" valueReference="31" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[3]" valueReference="32" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[4]" valueReference="33" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[5]" valueReference="34" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="eta_ref_ddot[6]" valueReference="35" causality="input" variability="continuous"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="36" causality="output" variability="discrete" initial="exact"><Real unit="N" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="37" causality="output" variability="discrete" initial="exact"><Real unit="N" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="38" causality="output" variability="discrete" initial="exact"><Real unit="N" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="39" causality="output" variability="discrete" initial="exact"><Real unit="N.m" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="40" causality="output" variability="discrete" initial="exact"><Real unit="N.m" start="0"/></ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="41" causality="output" variability="discrete" initial="exact"><Real unit="N.m" start="0"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="target" valueReference="0" causality="parameter" variability="fixed" initial="exact"><String start=""/></ScalarVariable>
    <ScalarVariable name="victim" valueReference="1" causality="parameter" variability="fixed" initial="exact"><String start=""/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
