// ABI version of the generated-code runtime. Generated controllers static_assert that the
// headers they are compiled with are the ones they were generated for; bump the number on any
// change to fusion.hpp, meta.hpp or monitors.hpp that generated code could notice.
#ifndef IB2C_ABI_HPP
#define IB2C_ABI_HPP

#define IB2C_ABI_VERSION 2

#endif  // IB2C_ABI_HPP
