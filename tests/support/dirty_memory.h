#pragma once
// A record default-initialised (as a local `T t;` is) in memory whose every byte is 0xff (NaN in
// every double): what a member without an initialiser holds then is not zero by chance.
#include <cstring>
#include <new>

namespace handforge::testing {

template <class T, class Check>
void check_in_dirty_memory(Check check) {
  alignas(T) unsigned char memory[sizeof(T)];
  std::memset(memory, 0xff, sizeof memory);
  const T* record = new (memory) T;
  check(*record);
  record->~T();
}

}  // namespace handforge::testing
