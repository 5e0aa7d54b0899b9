#include "dsaa/gige/device_server.hpp"

#include <arpa/inet.h>
#include <arv.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace dsaa::gige {

namespace {

// GigE Vision 2.0 bootstrap register: Model Name, 32 bytes.
constexpr uint32_t kGvbsModelNameOffset = 0x0068;
constexpr uint32_t kGvbsModelNameSize = 32;

// The fake camera's GenICam description with the PixelFormat enumeration reduced to `format`,
// so a client asking for any other format is refused by the device itself.
std::string genicam_with_single_format(PixelFormat format) {
  ArvFakeCamera* probe = arv_fake_camera_new("probe");
  size_t size = 0;
  const char* xml = arv_fake_camera_get_genicam_xml(probe, &size);
  std::string s(xml ? xml : "", xml ? size : 0);
  g_object_unref(probe);
  const auto begin = s.find("<Enumeration Name=\"PixelFormat\"");
  const auto end = begin == std::string::npos ? begin : s.find("</Enumeration>", begin);
  const auto value = begin == std::string::npos ? begin : s.find("<pValue>", begin);
  if (begin == std::string::npos || end == std::string::npos || value == std::string::npos ||
      value > end)
    throw GigeError("gige: Aravis fake camera GenICam XML has no PixelFormat enumeration");
  const auto head_end = s.find('>', begin) + 1;
  std::string entries = "\n\t\t<DisplayName>Pixel format</DisplayName>\n\t\t<EnumEntry Name=\"" +
                        std::string(to_string(format)) + "\" NameSpace=\"Standard\">\n\t\t\t<Value>" +
                        std::to_string(pfnc_code(format)) + "</Value>\n\t\t</EnumEntry>\n\t\t";
  return s.substr(0, head_end) + entries + s.substr(value);
}

void write_reg(ArvFakeCamera* fc, uint32_t address, uint32_t value) {
  arv_fake_camera_write_register(fc, address, value);
}

uint32_t read_reg(ArvFakeCamera* fc, uint32_t address) {
  guint32 v = 0;
  arv_fake_camera_read_register(fc, address, &v);
  return v;
}

// True when nothing else holds UDP port 3956 (GVCP) on `address`. The fake camera binds its
// control socket with SO_REUSEADDR, so a second device on one address would start and silently
// share the port; a probe bound without SO_REUSEADDR fails with EADDRINUSE instead.
bool gvcp_port_free(const std::string& address) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return true;
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(3956);
  inet_pton(AF_INET, address.c_str(), &sa.sin_addr);
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

bool address_on_interface(const std::string& address) {
  in_addr want{};
  if (inet_pton(AF_INET, address.c_str(), &want) != 1) return false;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (ifaddrs* i = list; i != nullptr && !found; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    found = reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr == want.s_addr;
  }
  freeifaddrs(list);
  return found;
}

void validate(const ServerConfig& c) {
  in_addr a{};
  if (inet_pton(AF_INET, c.address.c_str(), &a) != 1)
    throw GigeError("gige server: address '" + c.address + "' is not a dotted IPv4 address");
  if (c.serial.empty() || c.serial.size() > 15)
    throw GigeError("gige server: serial '" + c.serial + "' must have 1 to 15 characters");
  if (c.width < 1 || c.width > ARV_FAKE_CAMERA_SENSOR_WIDTH || c.height < 1 ||
      c.height > ARV_FAKE_CAMERA_SENSOR_HEIGHT)
    throw GigeError("gige server: sensor " + std::to_string(c.width) + "x" +
                    std::to_string(c.height) + " outside 1x1 .. " +
                    std::to_string(ARV_FAKE_CAMERA_SENSOR_WIDTH) + "x" +
                    std::to_string(ARV_FAKE_CAMERA_SENSOR_HEIGHT));
  // The fake camera's AcquisitionFramePeriod register accepts 1000 us .. 10 s.
  if (!std::isfinite(c.frame_rate_hz) || c.frame_rate_hz < 0.1 || c.frame_rate_hz > 1000.0)
    throw GigeError("gige server: frame_rate_hz " + std::to_string(c.frame_rate_hz) +
                    " outside 0.1 .. 1000");
  if (!std::isfinite(c.exposure_s) || c.exposure_s < 1e-6 || c.exposure_s > 1.0)
    throw GigeError("gige server: exposure_s " + std::to_string(c.exposure_s) +
                    " outside 1e-6 .. 1");
  if (!std::isfinite(c.packet_loss) || c.packet_loss < 0.0 || c.packet_loss >= 1.0)
    throw GigeError("gige server: packet_loss " + std::to_string(c.packet_loss) +
                    " outside [0, 1)");
}

void copy_region(const uint8_t* sensor, int sensor_width, const FrameRequest& r, uint8_t* data,
                 std::size_t size) {
  const std::size_t bpp = bytes_per_pixel(r.pixel_format);
  const std::size_t row = static_cast<std::size_t>(r.width) * bpp;
  if (row * static_cast<std::size_t>(r.height) > size) return;
  for (int y = 0; y < r.height; ++y)
    std::memcpy(data + static_cast<std::size_t>(y) * row,
                sensor + (static_cast<std::size_t>(r.y + y) * sensor_width + r.x) * bpp, row);
}

DeviceServer::DeviceServer(const ServerConfig& config, FrameSource source, const core::Clock& clock)
    : config_(config), source_(std::move(source)), clock_(clock) {
  validate(config_);
  if (!source_) throw GigeError("gige server " + config_.address + ": no frame source");
  if (!address_on_interface(config_.address))
    throw GigeError("gige server: address " + config_.address +
                    " is not assigned to any interface (add it: ip addr add " + config_.address +
                    "/8 dev lo)");

  if (!gvcp_port_free(config_.address))
    throw GigeError("gige server: GVCP port 3956 on " + config_.address +
                    " is already in use (another GigE Vision device on that address?)");

  char path[] = "/tmp/dsaa_gige_XXXXXX.xml";
  const int fd = mkstemps(path, 4);
  if (fd < 0) throw GigeError("gige server: cannot create a temporary GenICam file in /tmp");
  const std::string xml = genicam_with_single_format(config_.pixel_format);
  const bool written = ::write(fd, xml.data(), xml.size()) == static_cast<ssize_t>(xml.size());
  ::close(fd);
  if (!written) {
    ::unlink(path);
    throw GigeError("gige server: cannot write the GenICam file " + std::string(path));
  }
  ArvGvFakeCamera* gv = arv_gv_fake_camera_new_full(config_.address.c_str(),
                                                    config_.serial.c_str(), path);
  ::unlink(path);  // the fake camera has read it into memory
  if (gv == nullptr || !arv_gv_fake_camera_is_running(gv)) {
    if (gv) g_object_unref(gv);
    throw GigeError("gige server: cannot start a GigE Vision device on " + config_.address +
                    " (GVCP port 3956 already in use by another device on that address?)");
  }
  gv_camera_ = gv;
  ArvFakeCamera* fc = arv_gv_fake_camera_get_fake_camera(gv);
  fake_camera_ = fc;

  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, static_cast<uint32_t>(config_.width));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, static_cast<uint32_t>(config_.height));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<uint32_t>(config_.width));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_HEIGHT, static_cast<uint32_t>(config_.height));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_X_OFFSET, 0);
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_Y_OFFSET, 0);
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_PIXEL_FORMAT, pfnc_code(config_.pixel_format));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
            static_cast<uint32_t>(std::lround(1e6 / config_.frame_rate_hz)));
  write_reg(fc, ARV_FAKE_CAMERA_REGISTER_EXPOSURE_TIME_US,
            static_cast<uint32_t>(std::lround(config_.exposure_s * 1e6)));
  char model[kGvbsModelNameSize] = {};
  std::snprintf(model, sizeof model, "%s", config_.model.c_str());
  arv_fake_camera_write_memory(fc, kGvbsModelNameOffset, kGvbsModelNameSize, model);

  arv_fake_camera_set_fill_pattern(
      fc,
      [](ArvBuffer* buffer, void* self, guint32 exposure_us, guint32 /*gain*/,
         ArvPixelFormat pixel_format) {
        static_cast<DeviceServer*>(self)->fill(buffer, exposure_us, pixel_format);
      },
      this);
  set_packet_loss(config_.packet_loss);
}

DeviceServer::~DeviceServer() {
  if (gv_camera_) g_object_unref(static_cast<ArvGvFakeCamera*>(gv_camera_));  // joins its thread
}

void DeviceServer::set_packet_loss(double ratio) {
  if (!std::isfinite(ratio) || ratio < 0.0 || ratio >= 1.0)
    throw GigeError("gige server " + config_.address + ": packet_loss " + std::to_string(ratio) +
                    " outside [0, 1)");
  config_.packet_loss = ratio;
  g_object_set(G_OBJECT(gv_camera_), "gvsp-lost-ratio", ratio, nullptr);
}

void DeviceServer::fill(void* arv_buffer, uint32_t exposure_us, uint32_t pixel_format) {
  auto* buffer = static_cast<ArvBuffer*>(arv_buffer);
  auto* fc = static_cast<ArvFakeCamera*>(fake_camera_);
  // During the fill callback Aravis 0.8 has not yet set the buffer's received size (it reads 0),
  // but arv_fake_camera_fill_buffer has already checked that the allocation holds the payload
  // width * height * bits_per_pixel / 8 of the current registers, which is what is written here.
  size_t unused = 0;
  auto* data = static_cast<uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &unused)));
  FrameRequest r;
  r.frame_id = arv_buffer_get_frame_id(buffer);
  r.x = static_cast<int>(read_reg(fc, ARV_FAKE_CAMERA_REGISTER_X_OFFSET));
  r.y = static_cast<int>(read_reg(fc, ARV_FAKE_CAMERA_REGISTER_Y_OFFSET));
  r.width = static_cast<int>(read_reg(fc, ARV_FAKE_CAMERA_REGISTER_WIDTH));
  r.height = static_cast<int>(read_reg(fc, ARV_FAKE_CAMERA_REGISTER_HEIGHT));
  r.exposure_s = exposure_us * 1e-6;
  r.device_time_ns = clock_.now_ns();
  arv_buffer_set_timestamp(buffer, static_cast<guint64>(r.device_time_ns));  // the source may restamp
  if (data == nullptr) return;
  const std::size_t payload = static_cast<std::size_t>(r.width) * r.height *
                              ARV_PIXEL_FORMAT_BIT_PER_PIXEL(pixel_format) / 8;
  const auto format = from_pfnc_code(pixel_format);
  const bool region_ok = r.x >= 0 && r.y >= 0 && r.width > 0 && r.height > 0 &&
                         r.x + r.width <= config_.width && r.y + r.height <= config_.height;
  if (!format || *format != config_.pixel_format || !region_ok) {
    std::memset(data, 0, payload);  // a format or region this device cannot render: black
    return;
  }
  r.pixel_format = *format;
  source_(r, data, payload);
  arv_buffer_set_timestamp(buffer, static_cast<guint64>(r.device_time_ns));
  frames_served_.fetch_add(1);
}

}  // namespace dsaa::gige
