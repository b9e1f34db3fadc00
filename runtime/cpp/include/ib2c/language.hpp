// The language features generated controllers use beyond C++14, as macros that fall back to
// C++14 spellings, so that compilers without C++17 (avr-gcc 5.4) take the generated code.
#ifndef IB2C_LANGUAGE_HPP
#define IB2C_LANGUAGE_HPP

// An inline variable has one address in the program; without C++17 a namespace-scope constexpr
// array is one per translation unit (internal linkage), which only costs flash where it is used.
#if defined(__cpp_inline_variables)
#define IB2C_INLINE_VARIABLE inline
#else
#define IB2C_INLINE_VARIABLE
#endif

// A local that some configurations leave unused.
#if __cplusplus >= 201703L
#define IB2C_UNUSED [[maybe_unused]]
#elif defined(__GNUC__) || defined(__clang__)
#define IB2C_UNUSED [[gnu::unused]]
#else
#define IB2C_UNUSED
#endif

#endif  // IB2C_LANGUAGE_HPP
