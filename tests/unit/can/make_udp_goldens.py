#!/usr/bin/python3
# Prints the golden datagrams of udp_wire_test.cpp: python-can 4.1's own pack_message()
# (Debian python3-can, can/interfaces/udp_multicast/utils.py) on the test's four messages.
# Run once with /usr/bin/python3 and paste the hex strings; the test does not run it.
import can
from can.interfaces.udp_multicast.utils import pack_message

CASES = {
    "classic": can.Message(timestamp=1700000000.25, arbitration_id=0x011, is_extended_id=False,
                           data=[0x01, 0x7F, 0xFF]),
    "fd_extended": can.Message(timestamp=0.0, arbitration_id=0x1ABCDE0F, is_extended_id=True,
                               is_fd=True, bitrate_switch=True, data=bytes(range(12))),
    "remote": can.Message(timestamp=1.5, arbitration_id=0x7FF, is_extended_id=False,
                          is_remote_frame=True, dlc=4),
    "error": can.Message(timestamp=2.0, arbitration_id=0x44, is_extended_id=False,
                         is_error_frame=True, data=[0, 0x10, 0, 0, 0, 0, 0, 0]),
}

for name, message in CASES.items():
    print(f"{name}: {pack_message(message).hex()}")
