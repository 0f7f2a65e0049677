#!/usr/bin/python3
# The python-can side of python_interop_test: a real python-can 4.1 `udp_multicast` bus
# (Debian python3-can) on GROUP:PORT. Prints READY once joined, then one "RX ..." line per
# frame it receives (EXPECTED of them, each within TIMEOUT_S), then sends three frames of its
# own and prints "SENT 3". Exits 2 on a timeout. Runs inside the test's network namespace,
# since python-can's socket follows the default route.
#
# usage: python_can_peer.py GROUP PORT EXPECTED TIMEOUT_S
import sys

import can


def main() -> int:
    group, port = sys.argv[1], int(sys.argv[2])
    expected, timeout_s = int(sys.argv[3]), float(sys.argv[4])
    bus = can.Bus(interface="udp_multicast", channel=group, port=port, fd=True)
    try:
        print("READY", flush=True)
        for _ in range(expected):
            msg = bus.recv(timeout=timeout_s)
            if msg is None:
                print("TIMEOUT waiting for a frame", flush=True)
                return 2
            print(f"RX id={msg.arbitration_id:#x} ext={int(msg.is_extended_id)} dlc={msg.dlc} "
                  f"data={msg.data.hex()} fd={int(msg.is_fd)} brs={int(msg.bitrate_switch)} "
                  f"remote={int(msg.is_remote_frame)} error={int(msg.is_error_frame)}", flush=True)
        bus.send(can.Message(arbitration_id=0x321, data=[0xDE, 0xAD], is_extended_id=False))
        bus.send(can.Message(arbitration_id=0x1ABCDE01, data=[1, 2, 3, 4, 5, 6, 7, 8]))
        bus.send(can.Message(arbitration_id=0x055, data=bytes(range(16)), is_fd=True,
                             bitrate_switch=True, is_extended_id=False))
        print("SENT 3", flush=True)
        return 0
    finally:
        bus.shutdown()


if __name__ == "__main__":
    sys.exit(main())
