"""Serial side of the ACME bridge: Dynamixel Protocol 2.0 servos and the I/O-board protocol.

Pure modules (no rclpy, no *_msgs):

- `backend`: `SerialBackend`, the bridge backend over both devices (one worker thread each).
- `io_board`: codec and byte-fed framer of the I/O-board protocol (PROTOCOL.md).
- `dynamixel`: control table of the X-series servos and `DynamixelBus` over the ROBOTIS SDK.
- `io_link`: request/response transport of the I/O-board protocol over an injected port.
- `port`: exclusive, low-latency port opening, lock files with stale-PID detection, backoff.
- `tolerance`: consecutive-error counter that latches a fault.
- `config`: `SerialConfig`, the backend's parameters (``serial.*`` of the bridge).
- `emulators`: a Dynamixel bus and an I/O board on real pseudo-terminals, for tests and benchmarks.
"""
