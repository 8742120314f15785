// Per-asset GPU buffers or BVHs, built once and reused across frames. Procedural berries are
// unique per instance, so entries that the last frame did not use are released once the cache
// holds more than kKeep of them: memory stays flat over long runs.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>

namespace berrysynth::renderer {

template <typename T>
class AssetCache {
public:
    static constexpr size_t kKeep = 128;

    explicit AssetCache(std::function<void(T&)> release) : release_(std::move(release)) {}
    ~AssetCache() {
        for (auto& [id, e] : entries_) release_(e.value);
    }
    AssetCache(const AssetCache&) = delete;
    AssetCache& operator=(const AssetCache&) = delete;

    template <typename Make>
    T& Get(uint32_t asset_id, const Make& make) {
        auto it = entries_.find(asset_id);
        if (it == entries_.end()) it = entries_.emplace(asset_id, Entry{make(), frame_}).first;
        it->second.last_frame = frame_;
        return it->second.value;
    }

    // Call after each frame.
    void EndFrame() {
        if (entries_.size() > kKeep) {
            for (auto it = entries_.begin(); it != entries_.end();) {
                if (it->second.last_frame != frame_) {
                    release_(it->second.value);
                    it = entries_.erase(it);
                } else {
                    ++it;
                }
            }
        }
        ++frame_;
    }

    size_t size() const { return entries_.size(); }

private:
    struct Entry {
        T value;
        uint64_t last_frame;
    };
    std::function<void(T&)> release_;
    std::unordered_map<uint32_t, Entry> entries_;
    uint64_t frame_ = 0;
};

}  // namespace berrysynth::renderer
