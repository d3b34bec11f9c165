/* test_io.c: output files (io/outfile.h) and gnuplot's ARGs (io/gnuplot.h).
 *
 * Every kind of target the rule names: a new name, a regular file, a
 * symbolic link (dangling too), a device, a FIFO, standard output, a
 * directory that does not exist; that a failure leaves the old file and
 * no temporary; and that text handed to gnuplot is never run.
 */
#include <criterion/criterion.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/csv.h"
#include "io/gnuplot.h"
#include "io/infile.h"
#include "io/outfile.h"
#include "tests/unit/scratch.h"

/* A fresh scratch directory per test. */
static void setup(void) { test_scratch_begin("io"); }
static void teardown(void) { test_scratch_end(); }

/* Write text to path through io_out; returns io_out_commit's result. */
static int write_text(const char *path, const char *text, char *err, size_t errlen) {
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -1;
    fputs(text, o.f);
    return io_out_commit(&o, err, errlen);
}

/* The whole content of a file (static buffer). */
static const char *content(const char *path) {
    static char buf[4096];
    FILE *f = fopen(path, "r");
    cr_assert_not_null(f, "%s", path);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

Test(io, a_new_file_appears_whole_with_the_usual_mode, .init = setup, .fini = teardown) {
    char path[300], err[512];
    test_in_scratch(path, sizeof path, "new.txt");
    cr_assert_eq(write_text(path, "hello\n", err, sizeof err), 0, "%s", err);
    cr_assert_str_eq(content(path), "hello\n");
    struct stat st;
    cr_assert_eq(stat(path, &st), 0);
    mode_t mask = umask(0);
    umask(mask);
    cr_assert_eq(st.st_mode & 0777, 0666 & ~mask);
    cr_assert_eq(test_scratch_entries(), 1, "no temporary left");
}

Test(io, a_regular_file_is_replaced_keeping_its_mode, .init = setup, .fini = teardown) {
    char path[300], err[512];
    test_in_scratch(path, sizeof path, "old.txt");
    cr_assert_eq(write_text(path, "old\n", err, sizeof err), 0, "%s", err);
    cr_assert_eq(chmod(path, 0640), 0);
    struct stat before, after;
    cr_assert_eq(stat(path, &before), 0);
    cr_assert_eq(write_text(path, "new content\n", err, sizeof err), 0, "%s", err);
    cr_assert_str_eq(content(path), "new content\n");
    cr_assert_eq(stat(path, &after), 0);
    cr_assert_eq(after.st_mode & 0777, 0640);
    cr_assert_neq(after.st_ino, before.st_ino, "replaced by a rename, not rewritten");
}

Test(io, abort_and_failure_leave_the_old_file, .init = setup, .fini = teardown) {
    char path[300], err[512];
    test_in_scratch(path, sizeof path, "keep.txt");
    cr_assert_eq(write_text(path, "keep\n", err, sizeof err), 0, "%s", err);
    io_out o;
    cr_assert_eq(io_out_open(&o, path, err, sizeof err), 0, "%s", err);
    fputs("half", o.f);
    io_out_abort(&o);
    cr_assert_str_eq(content(path), "keep\n");
    cr_assert_eq(test_scratch_entries(), 1, "the temporary is gone");
    char missing[300];
    test_in_scratch(missing, sizeof missing, "no/such/dir/x.txt");
    cr_assert_eq(write_text(missing, "x", err, sizeof err), -1);
    cr_assert(strstr(err, "no/such/dir/x.txt: cannot write: No such file or directory"), "%s", err);
}

Test(io, a_symlink_stays_a_link_and_its_target_is_replaced, .init = setup, .fini = teardown) {
    char target[300], link[300], dangling[300], err[512];
    test_in_scratch(target, sizeof target, "target.txt");
    test_in_scratch(link, sizeof link, "link.txt");
    cr_assert_eq(write_text(target, "before\n", err, sizeof err), 0, "%s", err);
    cr_assert_eq(symlink("target.txt", link), 0);
    cr_assert_eq(write_text(link, "after\n", err, sizeof err), 0, "%s", err);
    struct stat st;
    cr_assert_eq(lstat(link, &st), 0);
    cr_assert(S_ISLNK(st.st_mode), "still a link");
    cr_assert_str_eq(content(target), "after\n");
    /* a link to a name that does not exist yet creates that name */
    test_in_scratch(dangling, sizeof dangling, "dangling.txt");
    cr_assert_eq(symlink("made.txt", dangling), 0);
    cr_assert_eq(write_text(dangling, "made\n", err, sizeof err), 0, "%s", err);
    char made[300];
    cr_assert_str_eq(content(test_in_scratch(made, sizeof made, "made.txt")), "made\n");
    cr_assert_eq(lstat(dangling, &st), 0);
    cr_assert(S_ISLNK(st.st_mode));
}

Test(io, a_device_is_written_in_place_never_replaced) {
    char err[512];
    cr_assert_eq(write_text("/dev/null", "gone\n", err, sizeof err), 0, "%s", err);
    struct stat st;
    cr_assert_eq(stat("/dev/null", &st), 0);
    cr_assert(S_ISCHR(st.st_mode), "/dev/null is still a device");
    if (access("/dev/full", W_OK) == 0) {
        cr_assert_eq(write_text("/dev/full", "no room\n", err, sizeof err), -1);
        cr_assert(strstr(err, "/dev/full: write failed: No space left on device"), "%s", err);
        cr_assert_eq(stat("/dev/full", &st), 0);
        cr_assert(S_ISCHR(st.st_mode), "/dev/full is still a device");
    }
}

Test(io, a_fifo_is_written_in_place, .init = setup, .fini = teardown) {
    char fifo[300], err[512];
    test_in_scratch(fifo, sizeof fifo, "pipe");
    cr_assert_eq(mkfifo(fifo, 0600), 0);
    pid_t pid = fork();
    cr_assert_geq(pid, 0);
    if (pid == 0) { /* the reader: exit 0 when it read exactly the text */
        int fd = open(fifo, O_RDONLY);
        char buf[64] = {0};
        ssize_t n = fd < 0 ? -1 : read(fd, buf, sizeof buf - 1);
        _exit(n == 6 && !strcmp(buf, "piped\n") ? 0 : 1);
    }
    cr_assert_eq(write_text(fifo, "piped\n", err, sizeof err), 0, "%s", err);
    int status;
    cr_assert_eq(waitpid(pid, &status, 0), pid);
    cr_assert(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the reader got the text");
    struct stat st;
    cr_assert_eq(lstat(fifo, &st), 0);
    cr_assert(S_ISFIFO(st.st_mode), "still a FIFO");
}

Test(io, dash_and_dev_stdout_are_standard_output, .init = setup, .fini = teardown) {
    char cap[300], err[512];
    test_in_scratch(cap, sizeof cap, "captured.txt");
    const char *names[2] = {"-", "/dev/stdout"};
    for (int k = 0; k < 2; k++) {
        fflush(stdout);
        int keep = dup(STDOUT_FILENO);
        int fd = open(cap, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        cr_assert_geq(fd, 0);
        dup2(fd, STDOUT_FILENO);
        close(fd);
        int rc = write_text(names[k], "to stdout\n", err, sizeof err);
        fflush(stdout);
        dup2(keep, STDOUT_FILENO);
        close(keep);
        cr_assert_eq(rc, 0, "%s: %s", names[k], err);
        cr_assert_str_eq(content(cap), "to stdout\n", "%s", names[k]);
        struct stat st;
        cr_assert_eq(lstat(cap, &st), 0);
        cr_assert(S_ISREG(st.st_mode));
    }
    cr_assert_eq(test_scratch_entries(), 1, "no temporary beside the captured file");
}

Test(io, a_library_writes_by_name, .init = setup, .fini = teardown) {
    char path[300], err[512];
    test_in_scratch(path, sizeof path, "byname.bin");
    io_out o;
    cr_assert_eq(io_out_open(&o, path, err, sizeof err), 0, "%s", err);
    const char *name = io_out_name(&o);
    cr_assert_null(o.f);
    FILE *f = fopen(name, "wb");
    cr_assert_not_null(f);
    fputs("bytes", f);
    fclose(f);
    cr_assert_eq(io_out_commit(&o, err, sizeof err), 0, "%s", err);
    cr_assert_str_eq(content(path), "bytes");
}

/* A script that draws nothing but writes its ARGs into the text file
 * named by ARG1 (gnuplot's `print` goes to `set print`). */
static void echo_script(FILE *f, void *arg) {
    (void)arg;
    fputs("set print ARG1\nprint ARG2\nprint ARG3\nunset print\n", f);
}

Test(io, text_reaches_gnuplot_as_data, .init = setup, .fini = teardown) {
    if (system("command -v gnuplot >/dev/null 2>&1")) cr_skip_test("gnuplot is not installed");
    char out[300], marker[300], err[512];
    test_in_scratch(out, sizeof out, "a`touch X`\"q'.txt");
    test_in_scratch(marker, sizeof marker, "PWNED");
    char evil[400];
    snprintf(evil, sizeof evil, "`touch %s` \"quoted\" 'single' \\ back\nnew line", marker);
    const char *outs[1] = {out};
    const char *texts[2] = {evil, "system(\"touch X\")"};
    cr_assert_eq(io_gnuplot(echo_script, NULL, outs, 1, texts, 2, "a test", err, sizeof err), 0,
                 "%s", err);
    cr_assert_eq(access(marker, F_OK), -1, "a backquote in a text ran a command");
    char want[1200];
    snprintf(want, sizeof want, "%s\nsystem(\"touch X\")\n", evil);
    cr_assert_str_eq(content(out), want);
}

Test(io, outputs_are_the_same_by_any_name, .init = setup, .fini = teardown) {
    char a[300], link[300], dots[400], other[300];
    test_in_scratch(a, sizeof a, "a.png");
    test_in_scratch(link, sizeof link, "link.png");
    test_in_scratch(other, sizeof other, "b.png");
    snprintf(dots, sizeof dots, "%s/./../%s/a.png", test_scratch, strrchr(test_scratch, '/') + 1);
    cr_assert_eq(symlink(a, link), 0);
    /* neither there yet: the same name in the same directory */
    cr_assert(io_out_same(a, link), "a dangling link to a");
    cr_assert(io_out_same(a, dots));
    cr_assert(!io_out_same(a, other));
    char err[512];
    cr_assert_eq(write_text(a, "x", err, sizeof err), 0, "%s", err);
    cr_assert(io_out_same(link, a), "a link to an existing file");
    cr_assert(io_out_same(dots, a));
    cr_assert(!io_out_same(a, other));
    cr_assert(!io_out_same("/dev/null", "/dev/null"), "a device takes any number of outputs");
}

/* path holds text, written with plain stdio. */
static void put(const char *path, const char *text, size_t len) {
    FILE *f = fopen(path, "wb");
    cr_assert_not_null(f);
    fwrite(text, 1, len, f);
    fclose(f);
}

Test(io, a_read_is_bounded_and_lines_end_in_newlines, .init = setup, .fini = teardown) {
    char path[300], err[512], *buf;
    size_t len;
    test_in_scratch(path, sizeof path, "in.txt");
    put(path, "a\r\nb\rc\n\rd", 9);
    cr_assert_eq(io_read_file(path, "a test file", 100, true, &buf, &len, err, sizeof err), 0, "%s",
                 err);
    cr_assert_str_eq(buf, "a\nb\nc\n\nd", "CRLF, CR alone and LF are each one line end");
    cr_assert_eq(len, 8);
    free(buf);
    cr_assert_eq(io_read_file(path, "a test file", 9, false, &buf, &len, err, sizeof err), 0);
    cr_assert_eq(len, 9, "binary reads keep every byte");
    free(buf);
    cr_assert_eq(io_read_file(path, "a test file", 8, true, &buf, &len, err, sizeof err), -1);
    cr_assert_null(buf);
    cr_assert(strstr(err, "larger than 8 bytes: not a test file"), "%s", err);
    cr_assert_eq(
        io_read_file("/dev/zero", "a test file", 1 << 16, true, &buf, &len, err, sizeof err), -1,
        "an endless file stops at the bound");
    cr_assert(strstr(err, "/dev/zero: larger than 65536 bytes"), "%s", err);
    put(path, "a\0b", 3);
    cr_assert_eq(io_read_file(path, "a test file", 100, true, &buf, &len, err, sizeof err), -1,
                 "a NUL in a text");
    cr_assert_eq(io_read_file(test_scratch, "a test file", 100, true, &buf, &len, err, sizeof err),
                 -1, "a directory");
}

/* Cleanups the signal test pushes: each removes its file. */
static void remove_file(void *path) { unlink(path); }

Test(io, a_signal_runs_the_cleanups_and_ends_by_the_signal, .init = setup, .fini = teardown) {
    static char first[300], second[300];
    test_in_scratch(first, sizeof first, "first");
    test_in_scratch(second, sizeof second, "second");
    put(first, "1", 1);
    put(second, "2", 1);
    int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
    for (int i = 0; i < 3; i++) {
        put(first, "1", 1);
        put(second, "2", 1);
        pid_t pid = fork();
        cr_assert_geq(pid, 0);
        if (pid == 0) {
            static io_cleanup a, b, popped;
            io_cleanup_push(&a, remove_file, first);
            io_cleanup_push(&popped, remove_file, second);
            io_cleanup_pop(&popped); /* popped: does not run */
            io_cleanup_push(&b, remove_file, first);
            raise(sigs[i]);
            _exit(0); /* not reached */
        }
        int status;
        cr_assert_eq(waitpid(pid, &status, 0), pid);
        cr_assert(WIFSIGNALED(status) && WTERMSIG(status) == sigs[i], "ended by signal %d",
                  sigs[i]);
        cr_assert_eq(access(first, F_OK), -1, "the pushed cleanup ran");
        cr_assert_eq(access(second, F_OK), 0, "the popped one did not");
    }
    /* an ignored signal stays ignored: the cleanups do not run */
    put(first, "1", 1);
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGTERM, SIG_IGN);
        static io_cleanup a;
        io_cleanup_push(&a, remove_file, first);
        raise(SIGTERM);
        _exit(7);
    }
    int status;
    waitpid(pid, &status, 0);
    cr_assert(WIFEXITED(status) && WEXITSTATUS(status) == 7, "an ignored SIGTERM ended it");
    cr_assert_eq(access(first, F_OK), 0);
}

Test(io, csv_records_fields_and_numbers_read_back) {
    char text[] = "a,\"b,\"\"c\"\"\",3\n\"two\nlines\",x\n\n,\n";
    char *cursor = text, *rec, *f[4];
    int lines;
    rec = io_csv_next(&cursor, &lines);
    cr_assert_eq(lines, 1);
    cr_assert_eq(io_csv_split(rec, f, 4), 3);
    cr_assert_str_eq(f[1], "b,\"c\"", "a quoted comma and doubled quotes");
    rec = io_csv_next(&cursor, &lines);
    cr_assert_eq(lines, 2, "a quoted line break keeps the record whole");
    cr_assert_eq(io_csv_split(rec, f, 4), 2);
    cr_assert_str_eq(f[0], "two\nlines");
    rec = io_csv_next(&cursor, &lines);
    cr_assert_str_eq(rec, "", "an empty line is an empty record");
    rec = io_csv_next(&cursor, &lines);
    cr_assert_eq(io_csv_split(rec, f, 4), 2, "two empty fields");
    cr_assert_null(io_csv_next(&cursor, &lines), "the end");
    char open[] = "\"never closed", after[] = "\"x\"y", many[] = "1,2,3";
    cr_assert_eq(io_csv_split(open, f, 4), -1);
    cr_assert_eq(io_csv_split(after, f, 4), -1);
    cr_assert_eq(io_csv_split(many, f, 2), -1);
    double v;
    cr_assert_eq(io_csv_read_number("1.490398085875", &v), 0);
    cr_assert_eq(v, 1.490398085875);
    static const char *const bad[] = {"", "nan", "inf", "-1", "1x", "1e999", "1e-400"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        cr_assert_eq(io_csv_read_number(bad[i], &v), -1, "'%s' taken", bad[i]);
    /* the writer's shortest form reads back as the same double */
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    io_csv_number(m, 0.1 + 0.2);
    fclose(m);
    cr_assert_eq(io_csv_read_number(buf, &v), 0);
    cr_assert_eq(v, 0.1 + 0.2, "%s", buf);
    cr_assert_str_eq(buf, "0.30000000000000004");
    free(buf);
}
