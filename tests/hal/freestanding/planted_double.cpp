// Self-test of the symbol check: double arithmetic on Cortex-M3 must be caught.
double qsmf_planted(double a, double b);
double qsmf_planted(double a, double b) { return a / b + 1.0; }
