#!/usr/bin/python3
"""A websocket policy server that pings its peer every 0.1 s and drops it when a pong has
not come within 0.3 s (openpi's websockets server does the same at 20 s / 20 s), while it
takes 1.0 s per inference. A client that does not answer pings while it waits loses the
connection before the reply. With CERT and KEY it serves wss:// (TLS). Prints
"listening on ws://127.0.0.1:PORT" (or wss://).

usage: ping_server.py [DURATION_S [CERT KEY]]
"""
import asyncio
import ssl
import sys

import msgpack
import numpy as np
import websockets


def pack_array(obj):
    if isinstance(obj, np.ndarray):
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str,
                b"shape": obj.shape}
    return obj


async def handler(ws, *_):
    await ws.send(msgpack.packb({}))
    async for _ in ws:
        await asyncio.sleep(1.0)
        actions = np.zeros((40, 29), np.float32)
        await ws.send(msgpack.packb({"actions": actions}, default=pack_array))


async def main():
    tls = None
    if len(sys.argv) > 3:
        tls = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
        tls.load_cert_chain(sys.argv[2], sys.argv[3])
    async with websockets.serve(handler, "127.0.0.1", 0, ping_interval=0.1, ping_timeout=0.3,
                                compression=None, max_size=None, ssl=tls) as server:
        port = server.sockets[0].getsockname()[1]
        scheme = "wss" if tls else "ws"
        print(f"listening on {scheme}://127.0.0.1:{port}", flush=True)
        await asyncio.sleep(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)


if __name__ == "__main__":
    asyncio.run(main())
