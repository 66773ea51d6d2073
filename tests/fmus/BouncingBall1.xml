<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="BouncingBall1" modelIdentifier="BouncingBall1" guid="{tests-bouncingball1}" numberOfContinuousStates="2" numberOfEventIndicators="1">
  <DefaultExperiment startTime="0" stopTime="3"/>
  <ModelVariables>
    <ScalarVariable name="h" valueReference="0" causality="output" variability="continuous"><Real start="1" fixed="true"/><DirectDependency/></ScalarVariable>
    <ScalarVariable name="v" valueReference="1" causality="output" variability="continuous"><Real start="0" fixed="true"/><DirectDependency/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="2" causality="internal" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="3" causality="internal" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="g" valueReference="4" causality="internal" variability="parameter"><Real start="9.81"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="5" causality="internal" variability="parameter"><Real start="0.7"/></ScalarVariable>
    <ScalarVariable name="fail_call" valueReference="6" causality="internal" variability="parameter" description="the shell's number of a call made to fail, negated: to return discard (0: none)"><Real start="0"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
