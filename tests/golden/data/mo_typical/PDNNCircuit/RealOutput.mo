within PDNNCircuit;
connector RealOutput = output Real "Output signal, V";
