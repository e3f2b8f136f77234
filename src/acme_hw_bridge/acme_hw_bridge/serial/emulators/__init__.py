"""Device emulators on real pseudo-terminals, for tests and benchmarks of the serial backend.

- `DynamixelBusEmulator`: X-series servos speaking Dynamixel Protocol 2.0.
- `IoBoardEmulator`: the ACME I/O board (protocol v2, PROTOCOL.md): the firmware core on emulated pins.
"""
from acme_hw_bridge.serial.emulators.dynamixel_bus import DynamixelBusEmulator, EmulatedServo
from acme_hw_bridge.serial.emulators.io_board import IoBoardEmulator

__all__ = ['DynamixelBusEmulator', 'EmulatedServo', 'IoBoardEmulator']
