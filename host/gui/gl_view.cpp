#include "gl_view.h"
#include "app/image_fit.h"

#include "app/overlay_text.h"

#include <epoxy/gl.h>

#include <stdexcept>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace caustic {
namespace {

unsigned compile(GLenum type, const char* src) {
    unsigned s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    int ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("OpenGL shader: ") + log);
    }
    return s;
}

unsigned link(const char* vs, const char* fs) {
    unsigned p = glCreateProgram();
    glAttachShader(p, compile(GL_VERTEX_SHADER, vs));
    glAttachShader(p, compile(GL_FRAGMENT_SHADER, fs));
    glLinkProgram(p);
    int ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("OpenGL: shader program does not link");
    return p;
}

const char* kImageVs = R"(#version 330 core
uniform vec4 rect;  // x0, y0, x1, y1 in clip space
out vec2 uv;
void main() {
    vec2 c = vec2((gl_VertexID & 1) != 0 ? 1.0 : 0.0, (gl_VertexID & 2) != 0 ? 1.0 : 0.0);
    uv = vec2(c.x, 1.0 - c.y);
    gl_Position = vec4(mix(rect.xy, rect.zw, c), 0.0, 1.0);
})";
const char* kImageFs = R"(#version 330 core
uniform sampler2D image;
in vec2 uv;
out vec4 colour;
void main() { colour = vec4(texture(image, uv).rgb, 1.0); })";
const char* kTextVs = R"(#version 330 core
layout(location = 0) in vec2 pos;
uniform vec2 viewport;
void main() { gl_Position = vec4(pos.x / viewport.x * 2.0 - 1.0, 1.0 - pos.y / viewport.y * 2.0, 0.0, 1.0); })";
const char* kTextFs = R"(#version 330 core
uniform vec4 tint;
out vec4 colour;
void main() { colour = tint; })";

}  // namespace

GlView::GlView() {
    image_program_ = link(kImageVs, kImageFs);
    text_program_ = link(kTextVs, kTextFs);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &text_vbo_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

GlView::~GlView() {
    glDeleteTextures(1, &texture_);
    glDeleteBuffers(1, &text_vbo_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(image_program_);
    glDeleteProgram(text_program_);
}

void GlView::set_image(const Image& img, double ev) {
    // the same tone mapping as the CLI's .png output, so the window shows what a PNG would
    float scale = (float)std::pow(2.0, ev);
    std::vector<unsigned char> px(img.rgb.size());
    for (size_t i = 0; i < px.size(); ++i) px[i] = to_srgb8(img.rgb[i] * scale);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE, px.data());
    tex_w_ = img.width;
    tex_h_ = img.height;
}

// The overlay's lines wrapped to max_px at the given text scale (app/overlay_text.h).
static std::vector<std::string> wrap_text(const std::string& text, float max_px, float scale) {
    return wrap_words(text, max_px, [scale](const std::string& s) {
        std::string t = s;
        return (double)stb_easy_font_width(t.data()) * scale;
    });
}

void GlView::draw(int fbw, int fbh, const std::vector<std::string>& lines, const std::string& centre, float ui_scale) {
    glViewport(0, 0, fbw, fbh);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glBindVertexArray(vao_);
    if (tex_w_ > 0) {
        // fit, keeping the aspect ratio (image_fit.h: the cursor's pixel is found the same way)
        ImageFit f = fit_image(tex_w_, tex_h_, fbw, fbh);
        double w = tex_w_ * f.scale / fbw, h = tex_h_ * f.scale / fbh;
        glUseProgram(image_program_);
        glUniform4f(glGetUniformLocation(image_program_, "rect"), (float)-w, (float)-h, (float)w, (float)h);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, texture_);
        glUniform1i(glGetUniformLocation(image_program_, "image"), 0);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    // the overlay: 1.5x stb_easy_font (its glyphs are about 7 pixels tall) times the display's
    // content scale, so it is as readable on a small or HiDPI window; lines wrapped to fit
    float s = 1.5f * ui_scale, margin = 6.0f * ui_scale, step = 11.0f * s;
    float y = margin;
    for (const auto& l : lines)
        for (const auto& w : wrap_text(l, fbw - 2.0f * margin, s)) {
            draw_text(w, margin, y, fbw, fbh, s);
            y += step;
        }
    if (!centre.empty()) {
        float cs = 2.0f * ui_scale;
        std::vector<std::string> c = wrap_text(centre, fbw - 2.0f * margin, cs);
        float cy = fbh * 0.5f - 0.5f * c.size() * 11.0f * cs;
        for (const auto& w : c) {
            draw_text(w, std::max(margin, fbw * 0.5f - 0.5f * stb_easy_font_width((char*)w.c_str()) * cs), cy, fbw, fbh, cs);
            cy += 11.0f * cs;
        }
    }
}

void GlView::draw_text(const std::string& text, float x, float y, int fbw, int fbh, float scale) {
    static char buffer[200000];
    std::string t = text;
    int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buffer, sizeof buffer);
    std::vector<float> tri;
    tri.reserve(quads * 12 * 2);
    for (int q = 0; q < quads; ++q) {
        const float* v = reinterpret_cast<const float*>(buffer + q * 4 * 16);  // x, y, z, colour per vertex
        auto vert = [&](int k) { tri.push_back(x + v[k * 4] * scale); tri.push_back(y + v[k * 4 + 1] * scale); };
        vert(0); vert(1); vert(2); vert(0); vert(2); vert(3);
    }
    glUseProgram(text_program_);
    glUniform2f(glGetUniformLocation(text_program_, "viewport"), (float)fbw, (float)fbh);
    glBindBuffer(GL_ARRAY_BUFFER, text_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    // a dark shadow, then the text
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<float> shifted = tri;
        if (pass == 0) for (size_t i = 0; i < shifted.size(); ++i) shifted[i] += 1.0f;
        glBufferData(GL_ARRAY_BUFFER, shifted.size() * sizeof(float), shifted.data(), GL_STREAM_DRAW);
        if (pass == 0) glUniform4f(glGetUniformLocation(text_program_, "tint"), 0.0f, 0.0f, 0.0f, 1.0f);
        else glUniform4f(glGetUniformLocation(text_program_, "tint"), 1.0f, 0.95f, 0.6f, 1.0f);
        glDrawArrays(GL_TRIANGLES, 0, (int)(shifted.size() / 2));
    }
    glDisableVertexAttribArray(0);
}

std::vector<unsigned char> GlView::read_pixels(int fbw, int fbh) {
    std::vector<unsigned char> px((size_t)fbw * fbh * 3), flipped(px.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, fbw, fbh, GL_RGB, GL_UNSIGNED_BYTE, px.data());
    for (int y = 0; y < fbh; ++y)
        std::copy(px.begin() + (size_t)(fbh - 1 - y) * fbw * 3, px.begin() + (size_t)(fbh - y) * fbw * 3, flipped.begin() + (size_t)y * fbw * 3);
    return flipped;
}

}  // namespace caustic
