"""Reading the Meshcat commands back out of a replay's static HTML."""

import base64
import re

import msgpack


def commands(text: str) -> list[dict]:
    """The Meshcat commands embedded in the static HTML (base64 msgpack), in order."""
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"\)', text)
    return [msgpack.unpackb(base64.b64decode(blob), ext_hook=lambda code, data: (code, data),
                            raw=False, strict_map_key=False) for blob in blobs]
