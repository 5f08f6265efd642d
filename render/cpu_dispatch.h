// VOXSTORE_CPU_CLONES: compiles a hot function twice, for x86-64-v3 (AVX2, FMA) and for the baseline
// target, and picks the clone once at load time from the CPU (GCC function multiversioning, an
// ifunc), so one portable binary uses the wider units where present. What a clone inlines is
// compiled for its target; what it calls out of line stays baseline code (always valid to call),
// so the linker never merges code of the two targets. Other compilers and targets get the
// baseline code alone, and so does a ThreadSanitizer build: an ifunc resolver runs before the TSan
// runtime is initialised and crashes the program at load.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__) && !defined(__SANITIZE_THREAD__)
#define VOXSTORE_CPU_CLONES [[gnu::target_clones("arch=x86-64-v3", "default")]]
#else
#define VOXSTORE_CPU_CLONES
#endif
