<?xml version="1.0" encoding="UTF-8"?>
<!-- The model description of all_types.c: a variable of every type in every causality. The
     Real input takes its unit from its declared type. -->
<fmiModelDescription fmiVersion="2.0" modelName="all types" guid="{0a11c0de-2f1e-4d7b-9a3c-all-types}"
                     generationTool="hand-written" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="all_types" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="N.m"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Mode" description="drive mode">
      <Enumeration>
        <Item name="Off" value="1"/>
        <Item name="Eco" value="2" description="economical"/>
        <Item name="Sport" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="gain" valueReference="0" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="u_real" valueReference="1" causality="input"><Real declaredType="Torque" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="y_real" valueReference="2" causality="output"><Real/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="double_gain" valueReference="3" causality="calculatedParameter" variability="fixed"><Real/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="elapsed" valueReference="4" causality="local"><Real/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="time" valueReference="5" causality="independent"><Real/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="offset" valueReference="0" causality="parameter" variability="fixed"><Integer start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="u_int" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="y_int" valueReference="2" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="label_length" valueReference="3" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="mode" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="u_mode" valueReference="5" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="y_mode" valueReference="6" causality="output" variability="discrete"><Enumeration declaredType="Mode"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="y_code" valueReference="7" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="u_string_length" valueReference="8" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="invert" valueReference="0" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="u_bool" valueReference="1" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="y_bool" valueReference="2" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed"><String start="abc"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="u_string" valueReference="1" causality="input" variability="discrete"><String start="in"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="y_string" valueReference="2" causality="output" variability="discrete"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="18"/>
      <Unknown index="21"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="18"/>
      <Unknown index="21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
