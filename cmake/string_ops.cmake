# aeroid_inline_string_ops(target): GCC on x86-64 zeroes and copies the
# fixed-size Eigen blocks of the per-point code (a 15 x 12 flight Jacobian, a
# 10 x 23 variable Jacobian, a 6 x 10 rotation, each at every RK4 stage
# point) with `rep stos` / `rep movs`, whose start-up on this project's AMD
# EPYC machines costs more than the stores: `perf annotate` of the HFB-320
# textbook run put a fifth to a third of the time of the equations' state
# Jacobian, the increment's evaluation, its chain to the state and its
# rotation on those instructions (BENCHMARKS.md, "Textbook case: HFB-320").
# Up to 2 KiB they become vector loops, larger ones call libc. Only how
# memory is filled and copied changes, not one floating-point operation, so
# every result keeps its bits. Applied to the numerical layers (model,
# estimation), PRIVATE: a target's own objects only.
include(CheckCXXCompilerFlag)
set(_aeroid_string_ops
    "-mmemset-strategy=vector_loop:2048:noalign,libcall:-1:noalign"
    "-mmemcpy-strategy=vector_loop:2048:noalign,libcall:-1:noalign")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(GET _aeroid_string_ops 0 _aeroid_memset)
  list(GET _aeroid_string_ops 1 _aeroid_memcpy)
  check_cxx_compiler_flag("${_aeroid_memset}" AEROID_HAVE_MEMSET_STRATEGY)
  check_cxx_compiler_flag("${_aeroid_memcpy}" AEROID_HAVE_MEMCPY_STRATEGY)
  if(AEROID_HAVE_MEMSET_STRATEGY AND AEROID_HAVE_MEMCPY_STRATEGY)
    set(AEROID_HAVE_STRING_OPS_STRATEGY ON)
  endif()
endif()

function(aeroid_inline_string_ops target)
  if(AEROID_HAVE_STRING_OPS_STRATEGY)
    target_compile_options(${target} PRIVATE ${_aeroid_string_ops})
  endif()
endfunction()
