// gzip decompression for compressed logs (the Radish CARMEN logs are .log.gz). Only this
// file and gzip.cc know about zlib.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "base/error.h"

namespace adit {

// Largest decompressed size accepted: far above any real log (the largest we have inflates
// to ~40 MB), low enough that a crafted "zip bomb" fails cleanly instead of exhausting memory.
constexpr std::size_t kMaxGunzipBytes = std::size_t{1} << 30;

// True if `bytes` starts with the gzip magic number 1f 8b.
bool IsGzip(std::string_view bytes);

// Inflates a gzip file, including several concatenated gzip members (as `cat a.gz b.gz`
// makes). Errors are "NAME: gzip: why" (damaged data, cut short, too large).
Outcome<std::string> Gunzip(std::string_view bytes, const std::string& name);

}  // namespace adit
