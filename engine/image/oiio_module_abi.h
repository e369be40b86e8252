// The C functions the OpenImageIO module (oiio_module.cpp) exports; oiio_library.cpp resolves them.
#pragma once

#define ATLAS_OIIO_ABI_VERSION 2
#define ATLAS_OIIO_UINT8 0
#define ATLAS_OIIO_UINT16 1
#define ATLAS_OIIO_FLOAT 2

extern "C" {
/// ATLAS_OIIO_ABI_VERSION of the module.
int atlas_oiio_abi_version();
/// Writes W x H x C pixels of `type` to `tmp` in the format `path`'s extension names; 1 on success,
/// else 0 with the reason in `error`.
int atlas_oiio_write(const char* path, const char* tmp, int width, int height, int channels, int type,
                     const void* pixels, char* error, int error_size);
/// Reads an image whole into memory as floats; a handle, or null with the reason in `error`.
void* atlas_oiio_texture_open(const char* path, int* channels, char* error, int error_size);
/// Bilinear lookup at NDC (s, t) (0..1 over the image, t down from the top row), periodic wrap;
/// writes `channels` floats (at most 4 are read by the caller). Thread-safe.
void atlas_oiio_texture_sample(const void* texture, float s, float t, float* rgba);
/// Frees a texture.
void atlas_oiio_texture_close(void* texture);
/// Reads an image's colour as 8-bit RGB exactly as stored (grey repeated; alpha dropped, never
/// applied): a buffer of width * height * 3 bytes to free with atlas_oiio_free, or null with the
/// reason in `error`.
unsigned char* atlas_oiio_read_rgb8(const char* path, int* width, int* height, char* error, int error_size);
/// Frees what atlas_oiio_read_rgb8 returned.
void atlas_oiio_free(void* buffer);
}
