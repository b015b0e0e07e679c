# hal/linux: SocketCAN backend
