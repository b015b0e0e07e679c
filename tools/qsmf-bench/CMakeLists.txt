# tools/qsmf-bench
