// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// A crash on demand inside SQLite's file writes, for the trait store's crash test: an SQLite
// VFS that forwards to the default one and, at the Nth write to any file (database, log or
// journal), writes only the first half of the buffer (a torn write) and then SIGKILLs the
// process. Install it only in a forked child: the process dies.

#include <signal.h>
#include <sqlite3.h>

#include <cstdlib>

namespace phenoarm::testing::crash_vfs {

struct File {
  sqlite3_file base;   // must come first: SQLite sees this
  sqlite3_file* real;  // the default VFS's file, stored right after this struct
};

inline sqlite3_vfs* real_vfs = nullptr;
inline sqlite3_vfs vfs{};
inline sqlite3_io_methods methods{};
inline long writes_left = 0;

inline sqlite3_file* real(sqlite3_file* f) {
  return reinterpret_cast<File*>(f)->real;
}

inline int xClose(sqlite3_file* f) {
  return real(f)->pMethods->xClose(real(f));
}
inline int xRead(sqlite3_file* f, void* buf, int n, sqlite3_int64 off) {
  return real(f)->pMethods->xRead(real(f), buf, n, off);
}
inline int xWrite(sqlite3_file* f, const void* buf, int n, sqlite3_int64 off) {
  if (--writes_left == 0) {
    real(f)->pMethods->xWrite(real(f), buf, n / 2, off);
    ::raise(SIGKILL);
  }
  return real(f)->pMethods->xWrite(real(f), buf, n, off);
}
inline int xTruncate(sqlite3_file* f, sqlite3_int64 size) {
  return real(f)->pMethods->xTruncate(real(f), size);
}
inline int xSync(sqlite3_file* f, int flags) {
  return real(f)->pMethods->xSync(real(f), flags);
}
inline int xFileSize(sqlite3_file* f, sqlite3_int64* size) {
  return real(f)->pMethods->xFileSize(real(f), size);
}
inline int xLock(sqlite3_file* f, int lock) {
  return real(f)->pMethods->xLock(real(f), lock);
}
inline int xUnlock(sqlite3_file* f, int lock) {
  return real(f)->pMethods->xUnlock(real(f), lock);
}
inline int xCheckReservedLock(sqlite3_file* f, int* out) {
  return real(f)->pMethods->xCheckReservedLock(real(f), out);
}
inline int xFileControl(sqlite3_file* f, int op, void* arg) {
  return real(f)->pMethods->xFileControl(real(f), op, arg);
}
inline int xSectorSize(sqlite3_file* f) {
  return real(f)->pMethods->xSectorSize(real(f));
}
inline int xDeviceCharacteristics(sqlite3_file* f) {
  return real(f)->pMethods->xDeviceCharacteristics(real(f));
}
inline int xShmMap(sqlite3_file* f, int region, int size, int extend, void volatile** out) {
  return real(f)->pMethods->xShmMap(real(f), region, size, extend, out);
}
inline int xShmLock(sqlite3_file* f, int offset, int n, int flags) {
  return real(f)->pMethods->xShmLock(real(f), offset, n, flags);
}
inline void xShmBarrier(sqlite3_file* f) {
  real(f)->pMethods->xShmBarrier(real(f));
}
inline int xShmUnmap(sqlite3_file* f, int del) {
  return real(f)->pMethods->xShmUnmap(real(f), del);
}
inline int xFetch(sqlite3_file* f, sqlite3_int64 off, int n, void** out) {
  return real(f)->pMethods->xFetch(real(f), off, n, out);
}
inline int xUnfetch(sqlite3_file* f, sqlite3_int64 off, void* p) {
  return real(f)->pMethods->xUnfetch(real(f), off, p);
}

inline int xOpen(sqlite3_vfs*, const char* name, sqlite3_file* f, int flags, int* out_flags) {
  File* file = reinterpret_cast<File*>(f);
  file->real = reinterpret_cast<sqlite3_file*>(file + 1);
  const int rc = real_vfs->xOpen(real_vfs, name, file->real, flags, out_flags);
  // SQLite calls xClose whenever pMethods is set, even after a failed open.
  if (file->real->pMethods) {
    methods.iVersion = file->real->pMethods->iVersion;
    file->base.pMethods = &methods;
  } else {
    file->base.pMethods = nullptr;
  }
  return rc;
}

/// Makes the crashing VFS the default: the `writes`-th file write from now on is torn and
/// kills the process.
inline void install(long writes) {
  writes_left = writes;
  real_vfs = sqlite3_vfs_find(nullptr);
  if (!real_vfs) std::abort();
  vfs = *real_vfs;
  vfs.zName = "phenoarm-crash";
  vfs.szOsFile = static_cast<int>(sizeof(File)) + real_vfs->szOsFile;
  vfs.pNext = nullptr;
  vfs.xOpen = xOpen;
  methods = sqlite3_io_methods{3,
                               xClose,
                               xRead,
                               xWrite,
                               xTruncate,
                               xSync,
                               xFileSize,
                               xLock,
                               xUnlock,
                               xCheckReservedLock,
                               xFileControl,
                               xSectorSize,
                               xDeviceCharacteristics,
                               xShmMap,
                               xShmLock,
                               xShmBarrier,
                               xShmUnmap,
                               xFetch,
                               xUnfetch};
  if (sqlite3_vfs_register(&vfs, 1) != SQLITE_OK) std::abort();
}

}  // namespace phenoarm::testing::crash_vfs
