# tools/vcan
