"""The backend: input checks at the edge, arrays to components and back, the tracer, and the one dispatch
entry point that runs a kernel on the compiled extension, NumPy component arrays, array-API namespaces,
Dask blocks or Python floats. It imports kernels and errors only, never a value type."""
