"""sparkd_client: the light sparkd client distribution (wire schema, codec, key space; no torch).

A subscriber on another machine installs only this package (numpy, msgpack, eclipse-zenoh,
httpx, websockets); the `sparkd` daemon imports its wire schema from here, never the reverse.
"""

__version__ = "0.1.0"
