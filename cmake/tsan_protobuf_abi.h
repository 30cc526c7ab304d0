// Force-included first in every C++ file of a ThreadSanitizer build
// (RELAYPLAN_TSAN; see the top CMakeLists.txt).
//
// Debian's libprotobuf is compiled without ThreadSanitizer. Protobuf 3.21's
// map_field.h gives MapFieldBase two more members (seq1_, seq2_: 80 instead of
// 72 bytes) when __SANITIZE_THREAD__ is defined, so code compiled with
// -fsanitize=thread and the library disagree on the layout of every map field
// (google.rpc.ErrorInfo.metadata): the library's reflection reads the wrong
// members and crashes in map.h. Reading protobuf's headers here once with the
// macro hidden gives our code the library's layout; their include guards keep
// every later include the same. Nothing else is hidden: libstdc++ fixed
// _GLIBCXX_TSAN in <cstddef> before, and the macro is back after.
#ifndef RELAYPLAN_CMAKE_TSAN_PROTOBUF_ABI_H_
#define RELAYPLAN_CMAKE_TSAN_PROTOBUF_ABI_H_

#include <cstddef>

#pragma push_macro("__SANITIZE_THREAD__")
#undef __SANITIZE_THREAD__
#include <google/protobuf/map_field.h>
#pragma pop_macro("__SANITIZE_THREAD__")

#endif  // RELAYPLAN_CMAKE_TSAN_PROTOBUF_ABI_H_
