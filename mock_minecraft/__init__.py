"""A drop-in MalmoEnv server that builds its world from mission XML."""
