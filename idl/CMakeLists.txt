# Message types: see idl/README
