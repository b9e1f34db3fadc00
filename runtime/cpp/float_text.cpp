// The text of doubles as Python writes them (`repr`), for the trace files of
// runtime/mcap_trace.py: a row of values joined by commas (a CSV line), and a JSON record
// whose shape every cycle repeats filled in with them (runtime/json_templates.py).
//
// Python's repr of a finite double is the shortest string of digits that reads back as the
// same double (the nearest such string when several are as short), laid out positionally
// when the decimal point falls after at most 16 digits and no more than 4 places before the
// first digit, else as d.ddde+XX; an integral value gets ".0". std::to_chars in its
// scientific form gives the same shortest digits (both are correctly rounded), so only the
// layout is done here.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace {

constexpr std::int64_t kLongest = 32;  // a double's text or an int64's, with room to spare

// Python's repr of `value` at `out`; the end of the text.
char* write_repr(char* out, double value) {
    if (std::isnan(value)) {
        std::memcpy(out, "nan", 3);
        return out + 3;
    }
    if (std::isinf(value)) {
        if (value < 0) *out++ = '-';
        std::memcpy(out, "inf", 3);
        return out + 3;
    }
    char text[kLongest];
    const std::to_chars_result written =
        std::to_chars(text, text + kLongest, value, std::chars_format::scientific);
    const char* p = text;
    if (*p == '-') {
        *out++ = '-';
        ++p;
    }
    char digits[kLongest];
    int count = 0;
    for (; p < written.ptr && *p != 'e'; ++p) {
        if (*p != '.') digits[count++] = *p;
    }
    ++p;  // 'e'
    const bool negative = *p == '-';
    int exponent = 0;
    for (++p; p < written.ptr; ++p) exponent = 10 * exponent + (*p - '0');
    if (negative) exponent = -exponent;
    const int point = exponent + 1;  // digits before the decimal point
    if (point <= -4 || point > 16) {
        *out++ = digits[0];
        if (count > 1) {
            *out++ = '.';
            std::memcpy(out, digits + 1, count - 1);
            out += count - 1;
        }
        *out++ = 'e';
        *out++ = negative ? '-' : '+';
        const int magnitude = negative ? -exponent : exponent;
        if (magnitude < 10) *out++ = '0';
        return std::to_chars(out, out + kLongest, magnitude).ptr;
    }
    if (point <= 0) {
        *out++ = '0';
        *out++ = '.';
        std::memset(out, '0', -point);
        out += -point;
        std::memcpy(out, digits, count);
        return out + count;
    }
    if (point >= count) {
        std::memcpy(out, digits, count);
        out += count;
        std::memset(out, '0', point - count);
        out += point - count;
        *out++ = '.';
        *out++ = '0';
        return out;
    }
    std::memcpy(out, digits, point);
    out += point;
    *out++ = '.';
    std::memcpy(out, digits + point, count - point);
    return out + (count - point);
}

// Is the text from `text` to `end` that of a number that is not finite (nan, inf, -inf)?
bool not_finite(const char* text, const char* end) {
    if (text < end && *text == '-') ++text;
    return text < end && (*text == 'n' || *text == 'i');
}

}  // namespace

extern "C" {

// The longest text one value can take [bytes].
std::int64_t ib2c_longest_value() { return kLongest; }

// The texts of `values[0..count)` joined by commas at `out` (room for
// count * ib2c_longest_value() bytes): the first `integers` values as integers, the others
// as repr. Text k starts at out[starts[k]]; starts[count] is the length plus one, as if a
// comma followed the last. Where `previous` is not null it holds the values of the row
// before, whose texts `ib2c_texts` wrote at `previous_text` and `previous_starts`: a value
// with the same bits has its text copied from there (most of a trace's values repeat from
// one cycle to the next). Returns the length written.
std::int64_t ib2c_texts(const double* values, std::int64_t count, std::int64_t integers,
                        char* out, std::int64_t* starts, const double* previous,
                        const char* previous_text, const std::int64_t* previous_starts) {
    char* end = out;
    for (std::int64_t k = 0; k < count; ++k) {
        starts[k] = end - out;
        if (previous != nullptr && std::memcmp(values + k, previous + k, sizeof(double)) == 0) {
            const std::int64_t length = previous_starts[k + 1] - previous_starts[k] - 1;
            std::memcpy(end, previous_text + previous_starts[k], length);
            end += length;
        } else if (k < integers) {
            end = std::to_chars(end, end + kLongest, static_cast<std::int64_t>(values[k])).ptr;
        } else {
            end = write_repr(end, values[k]);
        }
        *end++ = ',';
    }
    starts[count] = end - out;
    return count ? end - out - 1 : 0;
}

// A template filled in at `out`: `pieces` holds the record's JSON text between its holes,
// piece h from pieces[piece_starts[h]] to pieces[piece_starts[h + 1]] (`holes + 1` pieces);
// hole h takes text `order[h]` of `texts` (as `ib2c_texts` wrote them, at `text_starts`),
// `null` for a number that is not finite. `out` has room for the pieces and
// holes * ib2c_longest_value() bytes. Returns the length written.
std::int64_t ib2c_fill(const char* pieces, const std::int64_t* piece_starts,
                       std::int64_t holes, const std::int64_t* order, const char* texts,
                       const std::int64_t* text_starts, char* out) {
    char* end = out;
    for (std::int64_t h = 0;; ++h) {
        const std::int64_t length = piece_starts[h + 1] - piece_starts[h];
        std::memcpy(end, pieces + piece_starts[h], length);
        end += length;
        if (h == holes) break;
        const char* text = texts + text_starts[order[h]];
        const char* stop = texts + text_starts[order[h] + 1] - 1;  // before its comma
        if (not_finite(text, stop)) {
            std::memcpy(end, "null", 4);
            end += 4;
        } else {
            std::memcpy(end, text, stop - text);
            end += stop - text;
        }
    }
    return end - out;
}

}  // extern "C"
