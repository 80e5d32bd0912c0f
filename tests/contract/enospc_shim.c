/* A full disk, by LD_PRELOAD: once AMB_ENOSPC_AFTER bytes have gone to regular files (file descriptors > 2),
 * every further write fails with ENOSPC, and the one that crosses the limit is cut short, as on a real full
 * filesystem. Covers what the CLI's writers call (nm -D of the binary and its libraries): the fd-level calls of
 * Qt's QFile (SVG/PDF/PNG writers), libstdc++'s filebuf (std::ofstream: write, writev) and HDF5's sec2 driver
 * (pwrite, write), and the stdio calls of matio, HDF5 and the CSV writer (fwrite, fputs, fputc, fprintf, ...),
 * which glibc flushes through its internal __write that no preload can reach: those are counted when the bytes
 * are handed over, and a stream that hit the limit also fails its fflush and fclose.
 *
 * Environment: AMB_ENOSPC_AFTER=N (bytes, required to act; unset: pass everything through),
 *              AMB_ENOSPC_REPORT=1 (print one line to stderr at exit: bytes passed, calls refused, functions seen).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#undef fwrite_unlocked
#undef fputc_unlocked
#undef putc_unlocked
#undef putc
#undef fputs_unlocked

static long long g_limit = -1; /* -1: inactive */
static long long g_used = 0;
static long long g_refused = 0;
static unsigned g_seen = 0; /* bit per function name below */
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static const char* const kNames[] = {"write", "pwrite", "pwrite64", "writev", "pwritev", "pwritev64", "fwrite",
                                     "fputs", "fputc", "putc", "fprintf", "vfprintf", "__fprintf_chk",
                                     "__vfprintf_chk", "sendfile", "copy_file_range", "fallocate", "posix_fallocate",
                                     "fwrite_unlocked", "fputs_unlocked", "fputc_unlocked", "putc_unlocked"};
enum { W_WRITE, W_PWRITE, W_PWRITE64, W_WRITEV, W_PWRITEV, W_PWRITEV64, W_FWRITE, W_FPUTS, W_FPUTC, W_PUTC,
       W_FPRINTF, W_VFPRINTF, W_FPRINTF_CHK, W_VFPRINTF_CHK, W_SENDFILE, W_COPY_FILE_RANGE, W_FALLOCATE,
       W_POSIX_FALLOCATE, W_FWRITE_UNLOCKED, W_FPUTS_UNLOCKED, W_FPUTC_UNLOCKED, W_PUTC_UNLOCKED };

/* Streams that hit the limit (their later fflush/fclose fail too). */
#define MAX_FAILED 64
static FILE* g_failed[MAX_FAILED];

__attribute__((constructor)) static void shim_init(void) {
  const char* v = getenv("AMB_ENOSPC_AFTER");
  if (v && *v) g_limit = atoll(v);
}

__attribute__((destructor)) static void shim_report(void) {
  const char* r = getenv("AMB_ENOSPC_REPORT");
  if (!r || !*r) return;
  char line[1024];
  int n = snprintf(line, sizeof line, "enospc-shim: limit %lld, passed %lld bytes, refused %lld calls, seen:", g_limit,
                   g_used, g_refused);
  for (unsigned k = 0; k < sizeof kNames / sizeof kNames[0] && n < (int)sizeof line - 40; ++k)
    if (g_seen & (1u << k)) n += snprintf(line + n, sizeof line - n, " %s", kNames[k]);
  n += snprintf(line + n, sizeof line - n, "\n");
  ssize_t (*real_write)(int, const void*, size_t) = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  if (real_write) (void)!real_write(2, line, (size_t)n);
}

static void* real(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) {
    static const char msg[] = "enospc-shim: missing real function\n";
    ssize_t (*w)(int, const void*, size_t) = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
    if (w) (void)!w(2, msg, sizeof msg - 1);
    abort();
  }
  return f;
}
#define REAL(name) static __typeof__(&name) real_##name; if (!real_##name) real_##name = (__typeof__(&name))real(#name)

static int counted_fd(int fd) {
  if (g_limit < 0 || fd <= 2) return 0;
  struct stat st;
  return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

/* How many of n bytes may go to fd now (n if the fd is not counted); 0 with errno = ENOSPC when full. */
static size_t grant(int fd, size_t n, int which) {
  if (!counted_fd(fd)) return n;
  pthread_mutex_lock(&g_lock);
  g_seen |= 1u << which;
  long long left = g_limit - g_used;
  size_t g = left <= 0 ? 0 : ((long long)n < left ? n : (size_t)left);
  g_used += (long long)g;
  if (g < n) ++g_refused;
  pthread_mutex_unlock(&g_lock);
  if (g == 0 && n > 0) errno = ENOSPC;
  return g;
}

static void mark_failed(FILE* f) {
  pthread_mutex_lock(&g_lock);
  for (int k = 0; k < MAX_FAILED; ++k)
    if (!g_failed[k] || g_failed[k] == f) { g_failed[k] = f; break; }
  pthread_mutex_unlock(&g_lock);
  f->_flags |= 0x20; /* _IO_ERR_SEEN: ferror() reports it, as after a failed flush */
  errno = ENOSPC;
}

static int take_failed(FILE* f, int remove_it) {
  int found = 0;
  pthread_mutex_lock(&g_lock);
  for (int k = 0; k < MAX_FAILED; ++k)
    if (g_failed[k] == f) { found = 1; if (remove_it) g_failed[k] = NULL; }
  pthread_mutex_unlock(&g_lock);
  return found;
}

/* ---- fd level ---- */
ssize_t write(int fd, const void* buf, size_t n) {
  REAL(write);
  size_t g = grant(fd, n, W_WRITE);
  if (g == 0 && n > 0) return -1;
  return real_write(fd, buf, g);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t off) {
  REAL(pwrite);
  size_t g = grant(fd, n, W_PWRITE);
  if (g == 0 && n > 0) return -1;
  return real_pwrite(fd, buf, g, off);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t off) {
  REAL(pwrite64);
  size_t g = grant(fd, n, W_PWRITE64);
  if (g == 0 && n > 0) return -1;
  return real_pwrite64(fd, buf, g, off);
}

/* The first iovcnt' entries holding at most g bytes (the last one shortened in a copy). */
static int clip_iov(const struct iovec* iov, int cnt, size_t g, struct iovec* out, int cap) {
  int k = 0;
  for (; k < cnt && k < cap && g > 0; ++k) {
    out[k] = iov[k];
    if (out[k].iov_len > g) out[k].iov_len = g;
    g -= out[k].iov_len;
  }
  return k;
}

static size_t iov_total(const struct iovec* iov, int cnt) {
  size_t n = 0;
  for (int k = 0; k < cnt; ++k) n += iov[k].iov_len;
  return n;
}

ssize_t writev(int fd, const struct iovec* iov, int cnt) {
  REAL(writev);
  size_t n = iov_total(iov, cnt), g = grant(fd, n, W_WRITEV);
  if (g == n) return real_writev(fd, iov, cnt);
  if (g == 0) return -1;
  struct iovec c[64];
  return real_writev(fd, c, clip_iov(iov, cnt, g, c, 64));
}

ssize_t pwritev(int fd, const struct iovec* iov, int cnt, off_t off) {
  REAL(pwritev);
  size_t n = iov_total(iov, cnt), g = grant(fd, n, W_PWRITEV);
  if (g == n) return real_pwritev(fd, iov, cnt, off);
  if (g == 0) return -1;
  struct iovec c[64];
  return real_pwritev(fd, c, clip_iov(iov, cnt, g, c, 64), off);
}

ssize_t pwritev64(int fd, const struct iovec* iov, int cnt, off_t off) {
  REAL(pwritev64);
  size_t n = iov_total(iov, cnt), g = grant(fd, n, W_PWRITEV64);
  if (g == n) return real_pwritev64(fd, iov, cnt, off);
  if (g == 0) return -1;
  struct iovec c[64];
  return real_pwritev64(fd, c, clip_iov(iov, cnt, g, c, 64), off);
}

ssize_t sendfile(int out, int in, off_t* off, size_t n) {
  REAL(sendfile);
  size_t g = grant(out, n, W_SENDFILE);
  if (g == 0 && n > 0) return -1;
  return real_sendfile(out, in, off, g);
}

ssize_t sendfile64(int out, int in, off_t* off, size_t n) { return sendfile(out, in, off, n); }

ssize_t copy_file_range(int in, off_t* offin, int out, off_t* offout, size_t n, unsigned flags) {
  REAL(copy_file_range);
  size_t g = grant(out, n, W_COPY_FILE_RANGE);
  if (g == 0 && n > 0) return -1;
  return real_copy_file_range(in, offin, out, offout, g, flags);
}

int fallocate(int fd, int mode, off_t off, off_t len) {
  REAL(fallocate);
  if (counted_fd(fd) && g_used + len > g_limit) { g_seen |= 1u << W_FALLOCATE; errno = ENOSPC; return -1; }
  return real_fallocate(fd, mode, off, len);
}
int fallocate64(int fd, int mode, off_t off, off_t len) { return fallocate(fd, mode, off, len); }

int posix_fallocate(int fd, off_t off, off_t len) {
  REAL(posix_fallocate);
  if (counted_fd(fd) && g_used + len > g_limit) { g_seen |= 1u << W_POSIX_FALLOCATE; return ENOSPC; }
  return real_posix_fallocate(fd, off, len);
}
int posix_fallocate64(int fd, off_t off, off_t len) { return posix_fallocate(fd, off, len); }

/* ---- stdio ---- */
static size_t stream_grant(FILE* f, size_t n, int which) {
  size_t g = grant(fileno(f), n, which);
  if (g < n) mark_failed(f);
  return g;
}

size_t fwrite(const void* p, size_t size, size_t count, FILE* f) {
  REAL(fwrite);
  if (size == 0 || count == 0) return real_fwrite(p, size, count, f);
  size_t n = size * count, g = stream_grant(f, n, W_FWRITE);
  if (g == n) return real_fwrite(p, size, count, f);
  size_t whole = g / size;
  if (whole) real_fwrite(p, size, whole, f);
  errno = ENOSPC;
  return whole;
}

size_t fwrite_unlocked(const void* p, size_t size, size_t count, FILE* f) { return fwrite(p, size, count, f); }

int fputs(const char* s, FILE* f) {
  REAL(fputs);
  REAL(fwrite);
  size_t n = strlen(s), g = stream_grant(f, n, W_FPUTS);
  if (g == n) return real_fputs(s, f);
  if (g) real_fwrite(s, 1, g, f);
  errno = ENOSPC;
  return EOF;
}

int fputs_unlocked(const char* s, FILE* f) { return fputs(s, f); }

int fputc(int c, FILE* f) {
  REAL(fputc);
  if (stream_grant(f, 1, W_FPUTC) == 0) return EOF;
  return real_fputc(c, f);
}

int putc(int c, FILE* f) {
  REAL(putc);
  if (stream_grant(f, 1, W_PUTC) == 0) return EOF;
  return real_putc(c, f);
}
int _IO_putc(int c, FILE* f) { return putc(c, f); }
int fputc_unlocked(int c, FILE* f) { return fputc(c, f); }
int putc_unlocked(int c, FILE* f) { return putc(c, f); }

/* printf family: format into memory, then write what the limit allows. */
static int counted_vprintf(FILE* f, const char* fmt, va_list ap, int which) {
  REAL(fwrite);
  char* text = NULL;
  int n = vasprintf(&text, fmt, ap);
  if (n < 0) return n;
  size_t g = stream_grant(f, (size_t)n, which);
  size_t put = g ? real_fwrite(text, 1, g, f) : 0;
  free(text);
  if (g < (size_t)n || put < g) { errno = ENOSPC; return -1; }
  return n;
}

int vfprintf(FILE* f, const char* fmt, va_list ap) { return counted_vprintf(f, fmt, ap, W_VFPRINTF); }
int fprintf(FILE* f, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int r = counted_vprintf(f, fmt, ap, W_FPRINTF);
  va_end(ap);
  return r;
}
int __vfprintf_chk(FILE* f, int flag, const char* fmt, va_list ap) {
  (void)flag;
  return counted_vprintf(f, fmt, ap, W_VFPRINTF_CHK);
}
int __fprintf_chk(FILE* f, int flag, const char* fmt, ...) {
  (void)flag;
  va_list ap;
  va_start(ap, fmt);
  int r = counted_vprintf(f, fmt, ap, W_FPRINTF_CHK);
  va_end(ap);
  return r;
}

int fflush(FILE* f) {
  REAL(fflush);
  int r = real_fflush(f);
  if (f && take_failed(f, 0)) { errno = ENOSPC; return EOF; }
  return r;
}

int fclose(FILE* f) {
  REAL(fclose);
  int failed = take_failed(f, 1);
  int r = real_fclose(f);
  if (failed) { errno = ENOSPC; return EOF; }
  return r;
}
