// ABI version of the generated-code runtime. Generated controllers static_assert that the
// headers they are compiled with are the ones they were generated for; bump the number (and
// ABI_VERSION of ib2c.codegen.cpp_target) on any change to fusion.hpp, meta.hpp or monitors.hpp
// that generated code could notice, and on any change of the generated C ABI's names. 3: the
// output members carry the YAML names (before, `out_NAME`).
#ifndef IB2C_ABI_HPP
#define IB2C_ABI_HPP

#define IB2C_ABI_VERSION 3

#endif  // IB2C_ABI_HPP
