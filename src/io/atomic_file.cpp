#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <string>
#include <system_error>

#include "core/error.h"

namespace pm {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) { return std::generic_category().message(err); }

[[noreturn]] void fail(const fs::path& target, const std::string& what) {
    throw Error(FileLoc{target.string()}, what);
}

fs::path directoryOf(const fs::path& target) {
    fs::path dir = target.parent_path();
    return dir.empty() ? fs::path(".") : dir;
}

// The failures a user can fix by choosing another path, each with its own message; the generic
// strerror text ("No such file or directory") would not say which component is wrong.
void checkDirectory(const fs::path& target) {
    const fs::path dir = directoryOf(target);
    std::error_code ec;
    const fs::file_status dirStatus = fs::status(dir, ec);
    if (!fs::exists(dirStatus))
        fail(target, "output directory '" + dir.string() + "' does not exist");
    if (!fs::is_directory(dirStatus)) fail(target, "'" + dir.string() + "' is not a directory");
    if (fs::is_directory(fs::status(target, ec))) fail(target, "is a directory");
}

// Reserves a unique temporary beside target with O_EXCL, so that two writers (threads or
// processes) never share one; 0666 lets the umask decide the final file's permissions.
fs::path createTemporary(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    const std::string pid = std::to_string(::getpid());
    for (int attempt = 0;; ++attempt) {
        fs::path tmp = target;
        tmp += ".tmp-" + pid + "-" + std::to_string(counter++);
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            return tmp;
        }
        const int err = errno;
        if (err == EEXIST && attempt < 100) continue;
        checkDirectory(target);
        fail(target,
             "cannot create a file in '" + directoryOf(target).string() + "': " + reason(err));
    }
}

void syncFile(const fs::path& target, const fs::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(target, "cannot reopen temporary file: " + reason(errno));
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) fail(target, "cannot flush to disk: " + reason(err));
}

// Makes the rename itself durable. Best effort: some file systems refuse fsync on a directory,
// and the new content is complete either way.
void syncDirectory(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

void writeFileAtomically(const fs::path& target,
                         const std::function<void(const fs::path& tmp)>& writer) {
    const fs::path tmp = createTemporary(target);
    try {
        writer(tmp);
        syncFile(target, tmp);
        if (::rename(tmp.c_str(), target.c_str()) != 0) {
            const int err = errno;
            checkDirectory(target);
            fail(target, "cannot rename temporary file into place: " + reason(err));
        }
    } catch (const Error&) {
        ::unlink(tmp.c_str());
        throw;
    } catch (const std::exception& e) {
        // Foreign encoders (OpenEXR) throw their own types; name the target for them.
        ::unlink(tmp.c_str());
        fail(target, std::string("cannot write: ") + e.what());
    }
    syncDirectory(directoryOf(target));
}

void writeFileAtomically(const fs::path& target, std::string_view bytes) {
    writeFileAtomically(target, [&](const fs::path& tmp) {
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
        if (fd < 0) fail(target, "cannot open temporary file: " + reason(errno));
        const char* data = bytes.data();
        size_t left = bytes.size();
        while (left > 0) {
            const ssize_t n = ::write(fd, data, left);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int err = n < 0 ? errno : EIO;
                ::close(fd);
                fail(target, "cannot write: " + reason(err));
            }
            data += n;
            left -= static_cast<size_t>(n);
        }
        // close() is where some file systems (NFS) report a failed write.
        if (::close(fd) != 0) fail(target, "cannot write: " + reason(errno));
    });
}

void checkWritable(const fs::path& target) {
    checkDirectory(target);
    const fs::path probe = createTemporary(target);
    ::unlink(probe.c_str());
}

}  // namespace pm
