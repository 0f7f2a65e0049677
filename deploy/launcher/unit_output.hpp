// Where one unit's stdout+stderr go: appended as-is to LOG_DIR/<name>.log, and (unless quiet)
// line by line to the terminal as "[name] line", coloured per unit when stdout is a tty.
// Called from the supervisor loop only.
#pragma once

#include <string>
#include <vector>

namespace egomi::launch {

class UnitOutput {
 public:
  // Opens (appends to) log_path. Throws std::system_error naming it.
  UnitOutput(const std::string& name, const std::string& log_path, bool to_terminal, int colour_index);
  ~UnitOutput();
  UnitOutput(const UnitOutput&) = delete;
  UnitOutput& operator=(const UnitOutput&) = delete;

  // Reads what `fd` has now. false at end of file (the child closed its output).
  bool drain(int fd);
  // Writes a held partial line (at end of file).
  void flush();
  // A launcher note in the log file only ("[egomi] started pid 42: ...").
  void note(const std::string& text);
  // The last `n` lines of the log file.
  std::vector<std::string> tail(std::size_t n) const;
  const std::string& log_path() const { return log_path_; }

 private:
  void terminal_line(const std::string& line);

  std::string prefix_;
  std::string log_path_;
  int log_fd_ = -1;
  bool to_terminal_;
  std::string partial_;
};

}  // namespace egomi::launch
