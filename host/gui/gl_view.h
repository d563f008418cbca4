// gl_view.h - drawing in the preview window: the image as a texture (exposure and sRGB applied
// when it is uploaded) and a text overlay (stb_easy_font), with OpenGL 3.3 core through libepoxy.
#pragma once
#include <string>
#include <vector>

#include "render/image_io.h"

namespace caustic {

class GlView {
public:
    GlView();
    ~GlView();
    void set_image(const Image& img, double exposure_ev);
    // Draws the image fitted to the framebuffer, then the text lines (top left) if any.
    // ui_scale: framebuffer pixels per window unit (HiDPI), which the overlay's text follows.
    void draw(int fb_width, int fb_height, const std::vector<std::string>& lines, const std::string& centre_text, float ui_scale = 1.0f);
    // The framebuffer's pixels, top row first, RGB 8 bit.
    std::vector<unsigned char> read_pixels(int fb_width, int fb_height);
private:
    unsigned image_program_ = 0, text_program_ = 0, texture_ = 0, vao_ = 0, text_vbo_ = 0;
    int tex_w_ = 0, tex_h_ = 0;
    void draw_text(const std::string& text, float x, float y, int fb_width, int fb_height, float scale);
};

}  // namespace caustic
