<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Dahlquist1" modelIdentifier="Dahlquist1" guid="{tests-dahlquist1}" numberOfContinuousStates="1" numberOfEventIndicators="0">
  <DefaultExperiment startTime="0" stopTime="10"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous"><Real start="1" fixed="true"/><DirectDependency/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="1" causality="internal" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="internal" variability="parameter"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="stop_at" valueReference="3" causality="internal" variability="parameter"><Real start="-1"/></ScalarVariable>
    <ScalarVariable name="fail_at" valueReference="4" causality="internal" variability="parameter"><Real start="-1"/></ScalarVariable>
    <ScalarVariable name="fail_call" valueReference="5" causality="internal" variability="parameter" description="the shell's number of a call made to fail, negated: to return discard (0: none)"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true" canHandleEvents="false" canRejectSteps="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canSignalEvents="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true"/>
    </CoSimulation_StandAlone>
  </Implementation>
</fmiModelDescription>
