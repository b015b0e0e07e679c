// qsmf-uml-launch: starts Debian's user-mode Linux (linux.uml, kernel 6.1) on hosts whose XSAVE
// area does not have the size UML was built for.
//
// Why: UML 6.1 saves and restores its processes' FPU state with ptrace(PTRACE_GETREGSET /
// PTRACE_SETREGSET, NT_X86_XSTATE) into a fixed 832-byte struct _xstate (legacy 512 + header 64 +
// AVX 256). The host kernel refuses PTRACE_SETREGSET unless the buffer is exactly its own XSAVE
// size, so on a CPU with AVX-512, PKRU or AMX (sizes of 2696 to 11008 bytes) UML's first process
// dies with "ptrace set fp regs failed, errno = 14" and the kernel panics ("Attempted to kill
// init"). UML falls back to PTRACE_GETFPREGS/SETFPREGS (the 512-byte FXSAVE image: x87, MXCSR,
// xmm0-15) when the NT_X86_XSTATE probe fails, so this launcher installs a seccomp filter that
// makes exactly those two requests fail with EIO, then execs UML. The filter is inherited by UML
// and its host processes; nothing else is touched.
//
// The price: only x87/SSE state is carried across UML's context switches, so code inside UML
// must not keep values in AVX registers (ymm upper halves, zmm, k-masks) across kernel entries.
// vcan-run therefore turns glibc's AVX/AVX-512 string functions off inside UML (GLIBC_TUNABLES)
// and numpy's AVX dispatch (NPY_DISABLE_CPU_FEATURES); qsmf itself builds for the x86-64
// baseline (SSE2). Without the tunables, glibc's EVEX strchrnul made printf print its format
// unexpanded and kmod refuse every module.
//
//   qsmf-uml-launch --probe           prints "fxsave" (filter needed) or "xstate" (not needed)
//   qsmf-uml-launch PROGRAM ARGS...   applies the filter when needed, then execs PROGRAM
// QSMF_UML_FXSAVE=1 forces the filter, =0 forbids it.
#define _GNU_SOURCE  // syscall()
#include <cpuid.h>
#include <errno.h>
#include <linux/audit.h>
#include <linux/elf.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/ptrace.h>
#include <sys/syscall.h>
#include <unistd.h>

// sizeof(struct _xstate) in the x86-64 UAPI, which UML 6.1 passes as the NT_X86_XSTATE length.
enum { uml_xstate_size = 832 };

// The size in bytes of the XSAVE area for the features the host kernel enabled in XCR0
// (CPUID leaf 0xD, sub-leaf 0, EBX); 0 when the CPU has no XSAVE.
static unsigned host_xsave_size(void) {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_OSXSAVE)) return 0;
  __cpuid_count(0xD, 0, a, b, c, d);
  return b;
}

static int needs_fxsave(void) {
  const char* force = getenv("QSMF_UML_FXSAVE");
  if (force && strcmp(force, "1") == 0) return 1;
  if (force && strcmp(force, "0") == 0) return 0;
  const unsigned size = host_xsave_size();
  return size != 0 && size != uml_xstate_size;
}

static int install_filter(void) {
  struct sock_filter f[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_ptrace, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, args[0])),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, PTRACE_GETREGSET, 2, 0),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, PTRACE_SETREGSET, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, args[2])),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, NT_X86_XSTATE, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EIO & SECCOMP_RET_DATA)),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
  };
  struct sock_fprog prog = {(unsigned short)(sizeof f / sizeof f[0]), f};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
    fprintf(stderr, "qsmf-uml-launch: prctl(PR_SET_NO_NEW_PRIVS): %s\n", strerror(errno));
    return -1;
  }
  if (syscall(__NR_seccomp, SECCOMP_SET_MODE_FILTER, 0, &prog) != 0) {
    fprintf(stderr, "qsmf-uml-launch: seccomp(SECCOMP_SET_MODE_FILTER): %s\n", strerror(errno));
    return -1;
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 2 && strcmp(argv[1], "--probe") == 0) {
    printf("%s\n", needs_fxsave() ? "fxsave" : "xstate");
    return 0;
  }
  if (argc < 2 || argv[1][0] == '-') {
    fprintf(stderr, "usage: qsmf-uml-launch --probe | PROGRAM [ARGS...]\n");
    return 2;
  }
  if (needs_fxsave() && install_filter() != 0) return 1;
  execv(argv[1], argv + 1);
  fprintf(stderr, "qsmf-uml-launch: cannot run %s: %s\n", argv[1], strerror(errno));
  return 127;
}
