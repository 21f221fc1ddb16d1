#include "attention4d/recordings/mp4_frame_times.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// One box: its type and its body (the bytes after the header), as offsets into a buffer.
struct Box {
    std::string type;
    std::size_t body = 0, end = 0;
};

// Big-endian reads inside one box's body; running past the body is a damaged file.
class BoxReader {
public:
    BoxReader(const std::string& bytes, const Box& box, const std::string& name) : bytes_(bytes), box_(box), at_(box.body), name_(name) {}

    std::uint64_t uint(int size) {
        need(static_cast<std::size_t>(size));
        std::uint64_t value = 0;
        for (int i = 0; i < size; ++i) value = value << 8 | static_cast<unsigned char>(bytes_[at_++]);
        return value;
    }
    std::int64_t sint(int size) {
        const std::uint64_t value = uint(size);
        const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
        return static_cast<std::int64_t>(value ^ sign) - static_cast<std::int64_t>(sign);
    }
    void skip(std::size_t size) {
        need(size);
        at_ += size;
    }
    // Version and flags of a full box.
    std::pair<int, std::uint32_t> full_header() {
        const auto word = static_cast<std::uint32_t>(uint(4));
        return {static_cast<int>(word >> 24), word & 0xffffff};
    }
    // A count of entries of `entry_size` bytes each that must fit in what is left of the box.
    std::uint64_t count(std::size_t entry_size) {
        const std::uint64_t n = uint(4);
        if (entry_size > 0 && n > (box_.end - at_) / entry_size) fail("lists " + std::to_string(n) + " entries, more than the box holds");
        return n;
    }
    [[noreturn]] void fail(const std::string& problem) const { throw Error(name_ + ": MP4 box '" + box_.type + "' " + problem + " (damaged file)"); }

private:
    void need(std::size_t size) const {
        if (size > box_.end - at_) fail("ends before its fields do");
    }
    const std::string& bytes_;
    Box box_;
    std::size_t at_;
    const std::string& name_;
};

// The boxes directly inside [begin, end) of `bytes`.
std::vector<Box> children(const std::string& bytes, std::size_t begin, std::size_t end, const std::string& name) {
    std::vector<Box> boxes;
    for (std::size_t at = begin; at + 8 <= end;) {
        Box box;
        box.type = bytes.substr(at + 4, 4);
        BoxReader reader(bytes, {box.type, at, end}, name);
        std::uint64_t size = reader.uint(4);
        reader.skip(4);  // the type
        std::size_t header_size = 8;
        if (size == 1) {
            size = reader.uint(8);
            header_size = 16;
        } else if (size == 0) {
            size = end - at;  // to the end of the enclosing box (or file)
        }
        if (size < header_size || size > end - at) {
            throw Error(name + ": MP4 box '" + box.type + "' at byte " + std::to_string(at) + " runs past its parent (damaged file)");
        }
        box.body = at + header_size;
        box.end = at + static_cast<std::size_t>(size);
        boxes.push_back(box);
        at = box.end;
    }
    return boxes;
}

std::optional<Box> child(const std::string& bytes, const Box& parent, const std::string& type, const std::string& name) {
    for (const Box& box : children(bytes, parent.body, parent.end, name))
        if (box.type == type) return box;
    return std::nullopt;
}

// More frames than any recording has (16.7 M: six days at 30 frames/s): a damaged count, which
// must not make the reader allocate gigabytes.
constexpr std::uint64_t kMaxFrames = std::uint64_t{1} << 24;

// What the tables say about one track.
struct Track {
    std::uint32_t id = 0;
    bool video = false;
    std::uint64_t timescale = 0;
    std::optional<std::int64_t> media_time;  // the first non-empty edit's start (elst)
    std::uint64_t default_duration = 0;      // mvex/trex
    std::vector<std::int64_t> composition;   // per sample, in decode order: decode time + offset
    std::uint64_t listed_samples = 0;        // stsz's count
    std::uint64_t next_decode_time = 0;      // after the samples so far (fragments continue it)
};

void read_stbl(const std::string& bytes, const Box& stbl, Track& track, const std::string& name) {
    std::vector<std::int64_t> decode;
    std::vector<std::int64_t> offsets;
    for (const Box& box : children(bytes, stbl.body, stbl.end, name)) {
        BoxReader r(bytes, box, name);
        if (box.type == "stts") {
            r.full_header();
            const std::uint64_t entries = r.count(8);
            std::uint64_t t = 0;
            for (std::uint64_t e = 0; e < entries; ++e) {
                const std::uint64_t n = r.uint(4), delta = r.uint(4);
                if (decode.size() + n > kMaxFrames) r.fail("lists more samples than any video has");
                for (std::uint64_t k = 0; k < n; ++k, t += delta) decode.push_back(static_cast<std::int64_t>(t));
            }
            track.next_decode_time = t;
        } else if (box.type == "ctts") {
            r.full_header();  // version 0 says unsigned, but writers put negative offsets there too: read as FFmpeg does, signed
            const std::uint64_t entries = r.count(8);
            for (std::uint64_t e = 0; e < entries; ++e) {
                const std::uint64_t n = r.uint(4);
                const std::int64_t offset = r.sint(4);
                if (offsets.size() + n > kMaxFrames) r.fail("lists more samples than any video has");
                offsets.insert(offsets.end(), n, offset);
            }
        } else if (box.type == "stsz") {
            r.full_header();
            r.uint(4);  // the common size, or 0
            track.listed_samples = r.uint(4);
        }
    }
    if (!offsets.empty() && offsets.size() != decode.size()) {
        throw Error(name + ": MP4 boxes 'ctts' and 'stts' disagree on the number of frames (" + std::to_string(offsets.size()) + " and " +
                    std::to_string(decode.size()) + "): damaged file");
    }
    if (track.listed_samples != 0 && track.listed_samples != decode.size()) {
        throw Error(name + ": MP4 boxes 'stsz' and 'stts' disagree on the number of frames (" + std::to_string(track.listed_samples) + " and " +
                    std::to_string(decode.size()) + "): damaged file");
    }
    for (std::size_t i = 0; i < decode.size(); ++i) track.composition.push_back(decode[i] + (offsets.empty() ? 0 : offsets[i]));
}

Track read_trak(const std::string& bytes, const Box& trak, const std::string& name) {
    Track track;
    for (const Box& box : children(bytes, trak.body, trak.end, name)) {
        BoxReader r(bytes, box, name);
        if (box.type == "tkhd") {
            const int version = r.full_header().first;
            r.skip(version == 1 ? 16 : 8);
            track.id = static_cast<std::uint32_t>(r.uint(4));
        } else if (box.type == "edts") {
            if (const std::optional<Box> elst = child(bytes, box, "elst", name)) {
                BoxReader e(bytes, *elst, name);
                const int version = e.full_header().first;
                const std::uint64_t entries = e.count(version == 1 ? 20 : 12);
                for (std::uint64_t k = 0; k < entries && !track.media_time; ++k) {
                    e.uint(version == 1 ? 8 : 4);  // segment duration
                    const std::int64_t media_time = e.sint(version == 1 ? 8 : 4);
                    e.uint(4);                     // rate
                    if (media_time >= 0) track.media_time = media_time;  // −1: an empty edit (a delay)
                }
            }
        } else if (box.type == "mdia") {
            for (const Box& m : children(bytes, box.body, box.end, name)) {
                BoxReader mr(bytes, m, name);
                if (m.type == "mdhd") {
                    const int version = mr.full_header().first;
                    mr.skip(version == 1 ? 16 : 8);
                    track.timescale = mr.uint(4);
                } else if (m.type == "hdlr") {
                    mr.full_header();
                    mr.uint(4);  // pre_defined
                    track.video = bytes.substr(m.body + 8, 4) == "vide";
                } else if (m.type == "minf") {
                    if (const std::optional<Box> stbl = child(bytes, m, "stbl", name)) read_stbl(bytes, *stbl, track, name);
                }
            }
        }
    }
    return track;
}

// One movie fragment (moof): the samples its runs add to the tracks.
void read_moof(const std::string& bytes, const Box& moof, std::map<std::uint32_t, Track*>& tracks, const std::string& name) {
    for (const Box& traf : children(bytes, moof.body, moof.end, name)) {
        if (traf.type != "traf") continue;
        Track* track = nullptr;
        std::uint64_t default_duration = 0;
        for (const Box& box : children(bytes, traf.body, traf.end, name)) {
            BoxReader r(bytes, box, name);
            if (box.type == "tfhd") {
                const std::uint32_t flags = r.full_header().second;
                const auto id = static_cast<std::uint32_t>(r.uint(4));
                const auto found = tracks.find(id);
                if (found == tracks.end()) break;  // a track we do not follow
                track = found->second;
                default_duration = track->default_duration;
                if (flags & 0x1) r.uint(8);  // base data offset
                if (flags & 0x2) r.uint(4);  // sample description index
                if (flags & 0x8) default_duration = r.uint(4);
            } else if (box.type == "tfdt" && track) {
                const int version = r.full_header().first;
                track->next_decode_time = r.uint(version == 1 ? 8 : 4);
            } else if (box.type == "trun" && track) {
                const auto [version, flags] = r.full_header();
                const std::size_t entry = 4 * (((flags & 0x100) != 0) + ((flags & 0x200) != 0) + ((flags & 0x400) != 0) + ((flags & 0x800) != 0));
                const std::uint64_t n = r.count(entry);
                if (track->composition.size() + n > kMaxFrames) r.fail("lists more samples than any video has");
                if (flags & 0x1) r.uint(4);  // data offset
                if (flags & 0x4) r.uint(4);  // first sample's flags
                for (std::uint64_t k = 0; k < n; ++k) {
                    const std::uint64_t duration = flags & 0x100 ? r.uint(4) : default_duration;
                    if (flags & 0x200) r.uint(4);
                    if (flags & 0x400) r.uint(4);
                    const std::int64_t offset = flags & 0x800 ? (version == 0 ? static_cast<std::int64_t>(r.uint(4)) : r.sint(4)) : 0;
                    track->composition.push_back(static_cast<std::int64_t>(track->next_decode_time) + offset);
                    track->next_decode_time += duration;
                }
            }
        }
    }
}

std::vector<double> presentation_times(const Track& track, const std::string& name) {
    if (track.timescale == 0) throw Error(name + ": MP4 box 'mdhd' gives the video track a timescale of 0 (damaged file)");
    std::vector<std::int64_t> shown = track.composition;
    std::sort(shown.begin(), shown.end());
    // Samples before the edit list's start are decoded but not presented (FFmpeg discards them).
    if (track.media_time) {
        const auto first = std::lower_bound(shown.begin(), shown.end(), *track.media_time);
        if (first != shown.end()) shown.erase(shown.begin(), first);
    }
    std::vector<double> times;
    times.reserve(shown.size());
    for (std::int64_t t : shown) times.push_back(double(t - shown.front()) / double(track.timescale));
    return times;
}

// Reads the top-level boxes of `in` (size bytes), keeping only the bodies that hold timing
// (moov, moof): an mdat of gigabytes is skipped, not read.
std::optional<std::vector<double>> read_times(std::istream& in, std::uint64_t size, const std::string& name) {
    std::string bytes;  // moov and moof boxes, each whole, back to back
    std::vector<Box> kept;
    bool iso = false;
    for (std::uint64_t at = 0; at + 8 <= size;) {
        char header[16];
        in.seekg(static_cast<std::streamoff>(at));
        if (!in.read(header, 8)) break;
        const auto byte = [&](int i) { return static_cast<std::uint64_t>(static_cast<unsigned char>(header[i])); };
        std::uint64_t box_size = byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
        const std::string type(header + 4, 4);
        std::uint64_t header_size = 8;
        if (at == 0) {
            // ISO BMFF starts with ftyp; QuickTime files may start with moov, mdat, wide, free or skip.
            iso = type == "ftyp" || type == "moov" || type == "mdat" || type == "wide" || type == "free" || type == "skip";
            if (!iso) return std::nullopt;
        }
        if (box_size == 1) {
            if (!in.read(header + 8, 8)) break;
            box_size = 0;
            for (int i = 8; i < 16; ++i) box_size = box_size << 8 | byte(i);
            header_size = 16;
        } else if (box_size == 0) {
            box_size = size - at;
        }
        if (box_size < header_size || box_size > size - at) {
            // A box cut short at the file's end (a recording stopped mid-write) holds no tables we can use.
            if (type == "moov") throw Error(name + ": MP4 box 'moov' runs past the end of the file (damaged file)");
            break;
        }
        if (type == "moov" || type == "moof") {
            if (box_size > (std::uint64_t{1} << 30)) throw Error(name + ": MP4 box '" + type + "' claims more than 1 GiB (damaged file)");
            std::string box(static_cast<std::size_t>(box_size), '\0');
            in.seekg(static_cast<std::streamoff>(at));
            if (!in.read(box.data(), static_cast<std::streamsize>(box_size))) throw Error(name + ": could not read MP4 box '" + type + "'");
            kept.push_back({type, bytes.size() + static_cast<std::size_t>(header_size), bytes.size() + box.size()});
            bytes += box;
        }
        at += box_size;
    }
    std::vector<Track> tracks;
    for (const Box& box : kept) {
        if (box.type != "moov") continue;
        std::map<std::uint32_t, std::uint64_t> defaults;  // mvex/trex: a track's default sample duration
        for (const Box& b : children(bytes, box.body, box.end, name)) {
            if (b.type == "trak") tracks.push_back(read_trak(bytes, b, name));
            if (b.type == "mvex") {
                for (const Box& trex : children(bytes, b.body, b.end, name)) {
                    if (trex.type != "trex") continue;
                    BoxReader r(bytes, trex, name);
                    r.full_header();
                    const auto id = static_cast<std::uint32_t>(r.uint(4));
                    r.uint(4);  // sample description index
                    defaults[id] = r.uint(4);
                }
            }
        }
        for (Track& t : tracks)
            if (defaults.count(t.id)) t.default_duration = defaults[t.id];
    }
    const auto video = std::find_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.video; });
    if (video == tracks.end()) return std::nullopt;
    std::map<std::uint32_t, Track*> followed{{video->id, &*video}};
    for (const Box& box : kept)
        if (box.type == "moof") read_moof(bytes, box, followed, name);
    return presentation_times(*video, name);
}

}  // namespace

std::optional<std::vector<double>> mp4_frame_times(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the video");
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::uint64_t>(in.tellg());
    return read_times(in, size, path);
}

std::optional<std::vector<double>> mp4_frame_times_from_bytes(const std::string& bytes, const std::string& name) {
    std::istringstream in(bytes);
    return read_times(in, bytes.size(), name);
}

}  // namespace a4d
