#pragma once
/// Fixed-width text tables for the terminal (`rmpbench planners`, the table `rmpbench run` and
/// `merge` print), aligned by display width:
/// printf's %-Ns pads by bytes, so a cell with a multi-byte UTF-8 character (m/s², η_rep, ±) once
/// shifted the rest of its row left by a column per extra byte.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rmpbench {

/// Terminal columns of one code point: 0 for a combining mark or zero-width character, 2 for an
/// East Asian wide or fullwidth one, 1 otherwise (the ranges of Unicode's East Asian Width "W"/"F"
/// and general category Mn that matter in practice; wcwidth() would need a UTF-8 locale, which a
/// batch job's LANG=C is not).
inline int codePointWidth(uint32_t c) {
  if ((c >= 0x0300 && c <= 0x036F) || (c >= 0x1AB0 && c <= 0x1AFF) ||
      (c >= 0x1DC0 && c <= 0x1DFF) || (c >= 0x20D0 && c <= 0x20FF) ||
      (c >= 0xFE20 && c <= 0xFE2F) || c == 0x200B || c == 0x200C || c == 0x200D ||
      (c >= 0xFE00 && c <= 0xFE0F))
    return 0;
  if ((c >= 0x1100 && c <= 0x115F) || (c >= 0x2E80 && c <= 0x303E) ||
      (c >= 0x3041 && c <= 0x33FF) || (c >= 0x3400 && c <= 0x4DBF) ||
      (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0xA000 && c <= 0xA4CF) ||
      (c >= 0xAC00 && c <= 0xD7A3) || (c >= 0xF900 && c <= 0xFAFF) ||
      (c >= 0xFE30 && c <= 0xFE4F) || (c >= 0xFF00 && c <= 0xFF60) ||
      (c >= 0xFFE0 && c <= 0xFFE6) || (c >= 0x1F300 && c <= 0x1F64F) ||
      (c >= 0x1F900 && c <= 0x1F9FF) || (c >= 0x20000 && c <= 0x3FFFD))
    return 2;
  return 1;
}

/// Terminal columns of UTF-8 text: the sum of its code points' widths, not its bytes. A byte that
/// is not valid UTF-8 counts one column (as a terminal shows a replacement character).
inline size_t displayWidth(const std::string& s) {
  size_t width = 0;
  for (size_t i = 0; i < s.size();) {
    const unsigned char b = static_cast<unsigned char>(s[i]);
    const int extra = b < 0x80           ? 0
                      : (b >> 5) == 0x6  ? 1
                      : (b >> 4) == 0xE  ? 2
                      : (b >> 3) == 0x1E ? 3
                                         : -1;
    if (extra < 0 || i + extra >= s.size()) {
      ++width;  // a stray continuation byte, an invalid lead byte or a cut-off sequence
      ++i;
      continue;
    }
    uint32_t c = extra == 0 ? b : b & (0x3F >> extra);
    bool valid = true;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char n = static_cast<unsigned char>(s[i + k]);
      valid = valid && (n & 0xC0) == 0x80;
      c = (c << 6) | (n & 0x3F);
    }
    if (!valid) {
      ++width;
      ++i;
      continue;
    }
    width += codePointWidth(c);
    i += extra + 1;
  }
  return width;
}

/// `s` padded with spaces to `width` display columns (unchanged if it is as wide or wider).
inline std::string padded(const std::string& s, size_t width) {
  const size_t w = displayWidth(s);
  return w >= width ? s : s + std::string(width - w, ' ');
}

/// `s` padded on the left to `width` display columns (a right-aligned cell).
inline std::string paddedLeft(const std::string& s, size_t width) {
  const size_t w = displayWidth(s);
  return w >= width ? s : std::string(width - w, ' ') + s;
}

/// One row of a table: cell i starts at display column indent + Σ_{j<i} (widths[j] + 1); a cell
/// wider than its column goes on, and the row continues on a new line at the next cell's column,
/// so every cell still starts at its own column. Trailing spaces are dropped.
inline std::string tableRow(const std::vector<std::string>& cells,
                            const std::vector<size_t>& widths, size_t indent) {
  std::string line(indent, ' ');
  size_t col = indent, start = indent;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i > 0 && col >= start) {  // the previous cell ran over (or up to) this one's column
      while (!line.empty() && line.back() == ' ') line.pop_back();
      line += "\n" + std::string(start, ' ');
    } else {
      line += std::string(start - col, ' ');
    }
    line += cells[i];
    col = start + displayWidth(cells[i]);
    if (i < widths.size()) start += widths[i] + 1;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

/// The display width of each column: the widest of its cells in `rows`, at most `caps[i]` where
/// caps has an entry (wider cells then run over, tableRow), at least `min_width`.
inline std::vector<size_t> columnWidths(const std::vector<std::vector<std::string>>& rows,
                                        const std::vector<size_t>& caps = {},
                                        size_t min_width = 1) {
  std::vector<size_t> widths;
  for (const auto& row : rows)
    for (size_t i = 0; i < row.size(); ++i) {
      if (widths.size() <= i) widths.push_back(min_width);
      widths[i] = std::max(widths[i], displayWidth(row[i]));
    }
  for (size_t i = 0; i < widths.size() && i < caps.size(); ++i)
    widths[i] = std::min(widths[i], std::max(caps[i], min_width));
  return widths;
}

}  // namespace rmpbench
