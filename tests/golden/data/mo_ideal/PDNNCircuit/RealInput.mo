within PDNNCircuit;
connector RealInput = input Real "Input signal, V";
