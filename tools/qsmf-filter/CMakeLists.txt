# tools/qsmf-filter
