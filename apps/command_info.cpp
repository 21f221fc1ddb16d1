int main_command_info();
