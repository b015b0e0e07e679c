# boards/linux: qsmf-node
