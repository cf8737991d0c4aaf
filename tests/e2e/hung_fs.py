"""A folder that behaves like a hung network share: a tiny FUSE file system, spoken directly over
/dev/fuse (no library), in which files can be created and then every write after the first
`answered_writes` blocks until release() (as an NFS share whose server went away). Like a share
mounted `intr`, a blocked write that gets a signal (the kernel then sends FUSE_INTERRUPT) fails
with EINTR, so a process that exits is not held in the kernel; a program that waits for its own
blocked write still waits. Linux, root only; HungFs.mount() raises OSError where FUSE or
mounting is not permitted.

    with HungFs(path, answered_writes=1) as fs:   # path: an empty folder
        ...   # a program writing into path blocks in write()
        fs.release()  # unblocks every waiting write (they fail with EIO)
"""
import ctypes
import errno
import os
import stat
import struct
import threading
import time

# Opcodes and reply layouts of the FUSE kernel protocol (include/uapi/linux/fuse.h).
LOOKUP, FORGET, GETATTR, SETATTR, OPEN, WRITE, RELEASE, FLUSH, INIT, CREATE, INTERRUPT, DESTROY = \
    1, 2, 3, 4, 14, 16, 18, 25, 26, 35, 36, 38
NO_REPLY = (FORGET, 42)  # 42: BATCH_FORGET
IN_HEADER = struct.Struct("<IIQQIIII")  # len, opcode, unique, nodeid, uid, gid, pid, padding
OUT_HEADER = struct.Struct("<IiQ")  # len, error, unique
ROOT = 1


def attr(ino, mode, size=0):
    now = int(time.time())
    # ino, size, blocks, atime, mtime, ctime, 3 x nsec, mode, nlink, uid, gid, rdev, blksize, flags
    return struct.pack("<QQQQQQIIIIIIIIII", ino, size, 0, now, now, now, 0, 0, 0, mode, 1, 0, 0, 0, 4096, 0)


class HungFs:
    def __init__(self, path, answered_writes=0):
        self.path = str(path)
        self.answered_writes = answered_writes
        self.fd = -1
        self.files = {}  # name -> node id
        self.sizes = {}
        self.writes = 0
        self.blocked = []  # uniques of writes not answered
        self.released = False
        self.lock = threading.Lock()
        self.thread = None

    def mount(self):
        self.fd = os.open("/dev/fuse", os.O_RDWR)
        libc = ctypes.CDLL(None, use_errno=True)
        opts = "fd=%d,rootmode=40000,user_id=0,group_id=0" % self.fd
        if libc.mount(b"hungfs", self.path.encode(), b"fuse", 0, opts.encode()) != 0:
            e = ctypes.get_errno()
            os.close(self.fd)
            raise OSError(e, "mount fuse: " + os.strerror(e))
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()
        return self

    def __enter__(self):
        return self.mount()

    def __exit__(self, *exc):
        self.unmount()

    def reply(self, unique, error=0, body=b""):
        try:
            os.write(self.fd, OUT_HEADER.pack(OUT_HEADER.size + len(body), -error, unique) + body)
        except OSError:
            pass  # the request was interrupted or the file system is going away

    def entry(self, node, mode, size=0):
        # nodeid, generation, entry_valid, attr_valid, 2 x nsec, attr
        return struct.pack("<QQQQII", node, 0, 0, 0, 0, 0) + attr(node, mode, size)

    def serve(self):
        while True:
            try:
                req = os.read(self.fd, 1 << 20 | 4096)
            except OSError as e:
                if e.errno in (errno.EINTR, errno.EAGAIN):
                    continue
                return  # ENODEV: unmounted
            if len(req) < IN_HEADER.size:
                continue
            _, op, unique, node = IN_HEADER.unpack_from(req)[:4]
            body = req[IN_HEADER.size:]
            if op in NO_REPLY:
                continue
            if op == INTERRUPT:  # no reply of its own: the interrupted write fails
                target, = struct.unpack_from("<Q", body)
                with self.lock:
                    hit = target in self.blocked
                    if hit:
                        self.blocked.remove(target)
                if hit:
                    self.reply(target, errno.EINTR)
                continue
            if op == INIT:
                major, minor, readahead, _flags = struct.unpack_from("<IIII", body)
                # major, minor, max_readahead, flags, max_background, congestion, max_write, time_gran,
                # max_pages, map_alignment, flags2, unused[7]
                out = struct.pack("<IIIIHHIIHHI7I", 7, min(minor, 31), readahead, 0, 16, 12, 1 << 17, 1, 32, 0, 0,
                                  *([0] * 7))
                self.reply(unique, 0, out)
            elif op == LOOKUP:
                name = body.split(b"\0", 1)[0].decode()
                if node == ROOT and name in self.files:
                    n = self.files[name]
                    self.reply(unique, 0, self.entry(n, stat.S_IFREG | 0o644, self.sizes[n]))
                else:
                    self.reply(unique, errno.ENOENT)
            elif op == GETATTR:
                mode = stat.S_IFDIR | 0o755 if node == ROOT else stat.S_IFREG | 0o644
                self.reply(unique, 0, struct.pack("<QII", 0, 0, 0) + attr(node, mode, self.sizes.get(node, 0)))
            elif op == SETATTR:
                self.reply(unique, 0, struct.pack("<QII", 0, 0, 0) + attr(node, stat.S_IFREG | 0o644,
                                                                             self.sizes.get(node, 0)))
            elif op == CREATE:
                name = body[16:].split(b"\0", 1)[0].decode()
                n = self.files.setdefault(name, len(self.files) + 2)
                self.sizes.setdefault(n, 0)
                self.reply(unique, 0, self.entry(n, stat.S_IFREG | 0o644) + struct.pack("<QII", 0, 0, 0))
            elif op == OPEN:
                self.reply(unique, 0, struct.pack("<QII", 0, 0, 0))
            elif op == WRITE:
                _fh, _offset, size = struct.unpack_from("<QQI", body)
                with self.lock:
                    self.writes += 1
                    hang = not self.released and self.writes > self.answered_writes
                    if hang:
                        self.blocked.append(unique)
                if not hang:
                    self.sizes[node] = self.sizes.get(node, 0) + size
                    self.reply(unique, 0, struct.pack("<II", size, 0))
            elif op in (FLUSH, RELEASE):
                self.reply(unique, 0)
            elif op == DESTROY:
                self.reply(unique, 0)
                return
            else:
                self.reply(unique, errno.ENOSYS)

    def waiting_writes(self):
        with self.lock:
            return len(self.blocked)

    def release(self):
        """Answers every blocked write with EIO, and every later one at once."""
        with self.lock:
            self.released = True
            blocked, self.blocked = self.blocked, []
        for unique in blocked:
            self.reply(unique, errno.EIO)

    def unmount(self):
        self.release()
        libc = ctypes.CDLL(None, use_errno=True)
        libc.umount2(self.path.encode(), 2)  # MNT_DETACH
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1
