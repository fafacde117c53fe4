// The project's sertype for writers (components/runtime/serdata.hpp): a sample holds the CDR a
// Publisher writes, gives Cyclone every fragment inside the image's data as a reference to the
// message itself (no copy), a fragment across two pieces as the right bytes, keeps the message
// alive while Cyclone holds it, and is what a Publisher's topic writes with. That the bytes cross
// the wire and read back equal in another process, for every type, is
// CdrWriter.PublishedSamplesReadBackInAnotherProcess.
#include "components/runtime/serdata.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "components/runtime/publisher.hpp"
#include "components/runtime/subscription.hpp"
#include "msg/sensor_msgs.hpp"

namespace {

using lookout::runtime::serdata_of;
using sensor_msgs::msg::Image;

std::shared_ptr<Image> image_of(uint32_t width, uint32_t height) {
  auto m = std::make_shared<Image>();
  m->width = width;
  m->height = height;
  m->encoding = "rgb8";
  m->step = width * 3;
  m->data.resize(static_cast<std::size_t>(m->step) * height);
  for (std::size_t i = 0; i < m->data.size(); ++i) m->data[i] = static_cast<uint8_t>(i * 7 + 1);
  return m;
}

struct Sertype {
  ddsi_sertype* type =
      lookout::runtime::new_cdr_sertype(lookout::idl::TypeSupport<Image>::descriptor()->m_typename);
  ~Sertype() { ddsi_sertype_free(type); }
};

TEST(CdrSertype, FragmentsInsideTheImageAreTheMessagesOwnBytes) {
  Sertype st;
  auto image = image_of(1920, 1080);
  lookout::idl::CdrWriter w;
  lookout::idl::write_cdr(*image, w);
  const std::vector<uint8_t> expected = w.bytes();
  ddsi_serdata* sd = serdata_of(st.type, *image, image);
  ASSERT_NE(sd, nullptr);
  ASSERT_EQ(ddsi_serdata_size(sd), expected.size());
  const uint8_t* data = image->data.data();
  std::size_t data_at = 0;  // where the data starts in the sample: the first piece ends there
  w.for_each_piece([&](const uint8_t* p, std::size_t n) {
    if (p != data && data_at == 0) data_at = n;
  });
  ASSERT_GT(data_at, 4u);
  const std::size_t fragment = 16000;  // config/cyclonedds_loopback.xml's FragmentSize
  std::size_t referenced = 0;
  for (std::size_t off = 0; off < expected.size(); off += fragment) {
    const std::size_t n = std::min(fragment, expected.size() - off);
    ddsrt_iovec_t ref{};
    ddsi_serdata* held = ddsi_serdata_to_ser_ref(sd, off, n, &ref);
    ASSERT_NE(held, nullptr);
    ASSERT_EQ(ref.iov_len, n);
    const auto* p = static_cast<const uint8_t*>(ref.iov_base);
    EXPECT_EQ(std::vector<uint8_t>(p, p + n),
              std::vector<uint8_t>(expected.begin() + off, expected.begin() + off + n))
        << "the fragment at " << off;
    if (off >= data_at && off + n <= data_at + image->data.size()) {
      EXPECT_EQ(p, data + (off - data_at)) << "the fragment at " << off << " was copied";
      ++referenced;
    }
    ddsi_serdata_to_ser_unref(held, &ref);
  }
  // 389 fragments: the first holds the header and the fields before the data, and is copied.
  EXPECT_GE(referenced, (expected.size() + fragment - 1) / fragment - 2);
  // The whole sample at once, as Cyclone converts it for a reader of another sertype.
  std::vector<uint8_t> whole(expected.size());
  ddsi_serdata_to_ser(sd, 0, whole.size(), whole.data());
  EXPECT_EQ(whole, expected);
  ddsi_serdata_unref(sd);
}

TEST(CdrSertype, TheSampleKeepsTheMessageAlive) {
  Sertype st;
  auto image = image_of(320, 240);
  std::weak_ptr<Image> watch = image;
  ddsi_serdata* sd = serdata_of(st.type, *image, image);
  image.reset();
  EXPECT_FALSE(watch.expired()) << "Cyclone may still send from it";
  ddsi_serdata_unref(sd);
  EXPECT_TRUE(watch.expired());
}

TEST(CdrSertype, KeySamplesOfAKeylessTypeAreTheHeaderAlone) {
  Sertype st;
  auto image = image_of(4, 2);
  ddsi_serdata* sd = serdata_of(st.type, *image, image);
  ddsi_serdata* key = ddsi_serdata_to_untyped(sd);
  ASSERT_NE(key, nullptr);
  EXPECT_EQ(ddsi_serdata_size(key), 4u);
  EXPECT_TRUE(ddsi_serdata_eqkey(key, sd));
  ddsi_serdata_unref(key);
  ddsi_serdata_unref(sd);
}

TEST(CdrSertype, APublishersTopicWritesWithItAndAReaderOfTheIdlcTypeReadsIt) {
  using TS = lookout::idl::TypeSupport<Image>;
  auto context = lookout::runtime::Context::create();
  const std::string name = lookout::runtime::dds_topic_name("/serdata_test/image");
  const ddsi_sertype* sertype = nullptr;
  const dds_entity_t wt = context->writer_topic(name, TS::descriptor(), &sertype);
  ASSERT_GT(wt, 0);
  EXPECT_TRUE(lookout::runtime::is_cdr_sertype(sertype));
  // The same name and type with the idlc type's sertype, in the same participant, as the
  // process's subscriptions have it.
  const dds_entity_t rt = context->topic(name, TS::descriptor());
  ASSERT_GT(rt, 0);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t wr = dds_create_writer(context->participant(), wt, q, nullptr);
  const dds_entity_t rd = dds_create_reader(context->participant(), rt, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(wr, 0);
  ASSERT_GT(rd, 0);
  auto image = image_of(320, 240);
  ASSERT_EQ(dds_writecdr(wr, serdata_of(sertype, *image, image)), 0);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  ASSERT_EQ(dds_takecdr(rd, &sd, 1, &info, DDS_ANY_STATE), 1);
  EXPECT_FALSE(lookout::runtime::is_cdr_sertype(sd->type));
  Image back;
  EXPECT_EQ(lookout::runtime::read_serdata(sd, ddsi_serdata_size(sd), back), "");
  EXPECT_TRUE(back == *image);
  ddsi_serdata_unref(sd);
}

}  // namespace
