"""colony from Python. Today: the OVITO helpers (`colony.ovito`); the engine and the analysis come with the
Rust bindings of issue 21."""
