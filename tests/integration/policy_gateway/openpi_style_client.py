#!/usr/bin/python3
"""An openpi-style client for the replay server test (the official openpi_client cannot be
installed here: no PyPI). It follows openpi_client's documented wire behaviour:
msgpack_numpy (arrays as maps with bin keys b"__ndarray__", b"data", b"dtype", b"shape",
packed with use_bin_type), binary websocket frames, metadata frame first, one request in
flight, no compression, no size limit.

usage: openpi_style_client.py ws://HOST:PORT N   (prints one line per reply; exit 0 on success)
"""
import asyncio
import sys

import msgpack
import numpy as np
import websockets


def pack_array(obj):
    if isinstance(obj, (np.ndarray, np.generic)) and obj.dtype.kind in ("V", "O", "c"):
        raise ValueError(f"Unsupported dtype: {obj.dtype}")
    if isinstance(obj, np.ndarray):
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str,
                b"shape": obj.shape}
    if isinstance(obj, np.generic):
        return {b"__npgeneric__": True, b"data": obj.item(), b"dtype": obj.dtype.str}
    return obj


def unpack_array(obj):
    if b"__ndarray__" in obj:
        return np.ndarray(buffer=obj[b"data"], dtype=np.dtype(obj[b"dtype"]), shape=obj[b"shape"])
    if b"__npgeneric__" in obj:
        return np.dtype(obj[b"dtype"]).type(obj[b"data"])
    return obj


async def run(url, n):
    # Debian 12 ships websockets 10.4 (asyncio API; openpi_client uses websockets.sync,
    # which behaves the same on the wire).
    async with websockets.connect(url, compression=None, max_size=None, open_timeout=5) as ws:
        metadata = msgpack.unpackb(await asyncio.wait_for(ws.recv(), 5), object_hook=unpack_array)
        print("metadata", metadata)
        for _ in range(n):
            obs = {"state": np.zeros(29, np.float32),
                   "images": {"cam_high": np.zeros((3, 224, 224), np.uint8)},
                   "prompt": "pick up the cup"}
            obs["state"][[10, 13]] = 1.0  # right-hand rot6d columns of the identity
            obs["state"][[0, 3, 20, 23]] = 1.0
            await ws.send(msgpack.packb(obs, default=pack_array))
            reply = await asyncio.wait_for(ws.recv(), 5)
            if isinstance(reply, str):
                print("server error:", reply)
                return 1
            out = msgpack.unpackb(reply, object_hook=unpack_array)
            actions = out["actions"]
            print("actions", tuple(actions.shape), actions.dtype, "infer_ms",
                  round(out["server_timing"]["infer_ms"], 2))
            if not np.isfinite(actions).all():
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(asyncio.run(run(sys.argv[1], int(sys.argv[2]))))
