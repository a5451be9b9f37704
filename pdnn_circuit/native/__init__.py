"""The compiled circuit core: C sources, generated header, build and cache, the ctypes kernel."""
