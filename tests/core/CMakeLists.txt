# core tests: see issue 2
