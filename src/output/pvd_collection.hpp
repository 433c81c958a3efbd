#pragma once
// A ParaView Data (.pvd) collection: the list of (time, frame file) that
// ParaView opens as one time series.
//
// The whole file is rewritten atomically after every added frame. It is
// small (one line per frame), and rewriting means that at any instant the
// PVD on disk is complete and lists only frames that are themselves
// complete, so a run killed at any point can still be opened in ParaView.
//
// File format written (and read back by load()):
//   <?xml version="1.0"?>
//   <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
//     <Collection>
//       <DataSet timestep="0.5" group="" part="0" file="frames/particles_000001.vtu"/>
//     </Collection>
//   </VTKFile>
// timestep is printed as the shortest text that reads back to the same
// double; file is relative to the PVD's folder, with '/' separators.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace mpsoil {

class PvdCollection {
 public:
  struct Entry {
    double time = 0.0;  // physical time [s]
    std::string file;   // relative to the PVD's folder, '/' separated
    bool operator==(const Entry&) const = default;
  };

  // An empty collection for `pvd_path`; touches nothing on disk until the
  // first add() or write().
  explicit PvdCollection(std::filesystem::path pvd_path);
  // A collection continuing `entries` (e.g. after a restart). Checked like
  // add() does, but not written until the next add() or write().
  PvdCollection(std::filesystem::path pvd_path, std::vector<Entry> entries);

  // Reads an existing .pvd (one written by this class, or any flat PVD with
  // DataSet timestep/file attributes). Throws RuntimeFailure if it cannot be
  // read or is malformed.
  static PvdCollection load(const std::filesystem::path& pvd_path);

  // Appends a frame and rewrites the file. Times must increase strictly:
  // ParaView groups datasets of equal timestep into one step, so a repeated
  // time would silently merge two frames (std::invalid_argument otherwise).
  // Strong guarantee: if the write fails, the list is unchanged.
  void add(double time, std::string file);

  // Removes the entries with time >= `time` (a restart from a checkpoint at
  // `time` rewrites that frame and the ones after it) and returns how many
  // were removed. Does not write; the next add() or write() does.
  std::size_t discard_from(double time);

  // Replaces the whole list (checked like the constructor). Does not write.
  void set_entries(std::vector<Entry> entries);

  // Rewrites the file atomically from the current list.
  void write() const;

  const std::filesystem::path& path() const { return path_; }
  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }

  // The XML text write() puts on disk.
  std::string to_xml() const;

 private:
  static void check(const std::vector<Entry>& entries);

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace mpsoil
