/* The model description the CSV fuzz target and its checks read inputs for: an input of
 * every type, display units with offsets and extreme factors, a name holding brackets. */
#ifndef AUV_FUZZ_CSV_MODEL_H
#define AUV_FUZZ_CSV_MODEL_H

static const char model_xml[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"fuzzcsv\" guid=\"{fuzz-csv-1}\"\n"
    "  numberOfEventIndicators=\"0\">\n"
    "  <CoSimulation modelIdentifier=\"fuzzcsv\" canHandleVariableCommunicationStepSize=\"true\"\n"
    "    canInterpolateInputs=\"true\"/>\n"
    "  <UnitDefinitions>\n"
    "    <Unit name=\"rad\"><BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/></Unit>\n"
    "    <Unit name=\"K\"><BaseUnit K=\"1\"/><DisplayUnit name=\"degC\" factor=\"1\" offset=\"-273.15\"/>\n"
    "      <DisplayUnit name=\"tiny\" factor=\"1e-300\"/><DisplayUnit name=\"huge\" factor=\"1e300\" offset=\"1e300\"/></Unit>\n"
    "    <Unit name=\"m\"><BaseUnit m=\"1\"/><DisplayUnit name=\"mm\" factor=\"1000\"/>\n"
    "      <DisplayUnit name=\"km\" factor=\"0.001\"/></Unit>\n"
    "  </UnitDefinitions>\n"
    "  <TypeDefinitions>\n"
    "    <SimpleType name=\"Mode\"><Enumeration><Item name=\"a\" value=\"1\"/><Item name=\"b\" value=\"2\"/></Enumeration></SimpleType>\n"
    "  </TypeDefinitions>\n"
    "  <ModelVariables>\n"
    "    <ScalarVariable name=\"delta\" valueReference=\"0\" causality=\"input\" variability=\"continuous\"><Real unit=\"rad\" start=\"0\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"temp\" valueReference=\"1\" causality=\"input\" variability=\"continuous\"><Real unit=\"K\" start=\"300\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"len\" valueReference=\"2\" causality=\"input\" variability=\"discrete\"><Real unit=\"m\" start=\"0\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"u [m]\" valueReference=\"3\" causality=\"input\" variability=\"continuous\"><Real unit=\"m\" start=\"0\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"gain\" valueReference=\"4\" causality=\"parameter\" variability=\"tunable\"><Real start=\"1\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"y\" valueReference=\"5\" causality=\"output\" variability=\"continuous\"><Real/></ScalarVariable>\n"
    "    <ScalarVariable name=\"count\" valueReference=\"0\" causality=\"input\" variability=\"discrete\"><Integer start=\"0\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"mode\" valueReference=\"1\" causality=\"input\" variability=\"discrete\"><Enumeration declaredType=\"Mode\" start=\"1\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"on\" valueReference=\"0\" causality=\"input\" variability=\"discrete\"><Boolean start=\"false\"/></ScalarVariable>\n"
    "    <ScalarVariable name=\"label\" valueReference=\"0\" causality=\"input\" variability=\"discrete\"><String start=\"\"/></ScalarVariable>\n"
    "  </ModelVariables>\n"
    "  <ModelStructure><Outputs><Unknown index=\"6\" dependencies=\"\"/></Outputs></ModelStructure>\n"
    "</fmiModelDescription>\n";

#endif
