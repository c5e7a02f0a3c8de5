"""The Zenoh bus: key expressions (keys.py), the wire format (wire.py), sessions (session.py),
the router process (router.py) and the bus proxy robot (proxy.py)."""
