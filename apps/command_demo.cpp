int main_command_demo();
