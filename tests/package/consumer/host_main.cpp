// The host consumer: prints the result; exit 0 when the step settled and frames came out.
#include <stdio.h>

#include "consumer.hpp"

int main() {
  const ConsumerResult r = consumer_run();
  printf("consumer fnv=0x%08x frames=%u settled=%d\n", unsigned(r.fnv), unsigned(r.frames),
         int(r.step_settled));
  return r.step_settled && r.frames > 0 ? 0 : 1;
}
