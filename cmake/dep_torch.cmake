# libtorch (Debian's libtorch-dev, CPU only). Its config brings the target "torch"; only the
# modules that own networks (nn, detect, complete, localize) link it, privately, and keep its
# headers out of their public headers (one translation unit with torch takes ~40 s to compile).
find_package(Torch CONFIG REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/Torch)
# Torch's config adds its own flags to TORCH_CXX_FLAGS (the ABI define); targets get them through
# the imported target's interface, so nothing is added globally here.
