#pragma once
/// @file counted_decoding.hpp
/// A generated type whose undecodable samples are counted rather than lost. Fast DDS drops a sample
/// whose deserialize() fails inside take() and tells nobody (no status, no listener call), so a reader
/// that must account for every sample registers this wrapper under the generated type's name: the bytes on
/// the wire are the same, and each failure (truncated CDR, a length that lies, garbage; and any exception,
/// which the generated code would let escape into Fast DDS) increments a counter the reader's owner reads.

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace fabl_dds_node
{

using DecodeFailures = std::atomic<std::uint64_t>;

template<typename PubSubType>
class CountedDecoding : public eprosima::fastdds::dds::TopicDataType
{
public:
  explicit CountedDecoding(std::shared_ptr<DecodeFailures> failures) : failures_(std::move(failures))
  {
    setName(inner_.getName());
    m_typeSize = inner_.m_typeSize;
    m_isGetKeyDefined = inner_.m_isGetKeyDefined;
    auto_fill_type_object(inner_.auto_fill_type_object());
    auto_fill_type_information(inner_.auto_fill_type_information());
  }

  bool serialize(void * data, eprosima::fastrtps::rtps::SerializedPayload_t * payload) override
  {
    return inner_.serialize(data, payload);
  }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t * payload, void * data) override
  {
    bool ok = false;
    try {
      ok = inner_.deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) {failures_->fetch_add(1, std::memory_order_relaxed);}
    return ok;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void * data) override
  {
    return inner_.getSerializedSizeProvider(data);
  }
  void * createData() override {return inner_.createData();}
  void deleteData(void * data) override {inner_.deleteData(data);}
  bool getKey(void * data, eprosima::fastrtps::rtps::InstanceHandle_t * handle, bool force_md5 = false) override
  {
    return inner_.getKey(data, handle, force_md5);
  }
  bool is_bounded() const override {return inner_.is_bounded();}
  bool is_plain() const override {return inner_.is_plain();}

private:
  PubSubType inner_;
  std::shared_ptr<DecodeFailures> failures_;
};

/// The type support of PubSubType, its decoding failures counted in @p failures.
template<typename PubSubType>
eprosima::fastdds::dds::TypeSupport counted_type_support(std::shared_ptr<DecodeFailures> failures)
{
  return eprosima::fastdds::dds::TypeSupport(new CountedDecoding<PubSubType>(std::move(failures)));
}

}  // namespace fabl_dds_node
