"""The MalmoEnv wire-protocol client: the only agent-side code that touches sockets."""
